#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <lilv/lilv.h>

namespace duet::host {

class World;

/// What a parameter holds (its rdfs:range).
enum class ParameterType {
    string,   ///< atom:String (also atom:Path and atom:URI, edited as text)
    integer,  ///< atom:Int
    floating, ///< atom:Float
    boolean,  ///< atom:Bool
};

/// A parameter's value, of the type its range says: text for a string, else a number.
using ParameterValue = std::variant<std::string, std::int32_t, float, bool>;

/// One parameter a plugin lets its host set (patch:writable): an lv2:Parameter that the host
/// sends as patch:Set on the plugin's control input, as jalv and Carla do, and that the plugin
/// keeps in its state under the same URI.
struct ParameterInfo {
    std::string uri;
    std::string label;   ///< rdfs:label; the URI when it has none
    std::string comment; ///< rdfs:comment, or empty
    ParameterType type = ParameterType::string;
    std::optional<double> minimum; ///< lv2:minimum of a number, when given
    std::optional<double> maximum; ///< lv2:maximum of a number, when given
    std::string range_uri;         ///< the atom type's URI (LV2_ATOM__String, …)

    friend bool operator==(const ParameterInfo&, const ParameterInfo&) = default;
};

/// The plugin's patch:writable parameters of a type the host can send (others are left out), by
/// URI.
std::vector<ParameterInfo> describe_parameters(const World& world, const LilvPlugin* plugin);

/// Whether `value` is of parameter `info`'s type and within its range; the problem when not.
std::optional<std::string> parameter_problem(const ParameterInfo& info,
                                             const ParameterValue& value);

/// The value as text, for a status line or a field: a string as it is, a number in the C locale,
/// a boolean "1" or "0".
std::string parameter_text(const ParameterValue& value);
/// Text read as a value of parameter `info`'s type (parameter_text()'s inverse; a boolean also
/// reads "true"/"false", "on"/"off"); nullopt when it does not read as one, whole. The range is
/// not checked (parameter_problem() does).
std::optional<ParameterValue> parameter_from_text(const ParameterInfo& info,
                                                  const std::string& text);

} // namespace duet::host
