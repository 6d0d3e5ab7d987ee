#include "window/control_ports.hpp"

#include "host/port_info.hpp"

#include <array>
#include <string_view>
#include <utility>

namespace duet::window {

namespace {

constexpr const char* kUnitsPrefix = "http://lv2plug.in/ns/extensions/units#";
constexpr const char* kUnitsUnit = "http://lv2plug.in/ns/extensions/units#unit";
constexpr const char* kUnitsSymbol = "http://lv2plug.in/ns/extensions/units#symbol";
constexpr const char* kTrigger = "http://lv2plug.in/ns/ext/port-props#trigger";

/// The LV2 units ontology's symbols (its units.ttl), for worlds that did not load it.
constexpr std::array<std::pair<std::string_view, std::string_view>, 24> kUnitSymbols = {{
    {"s", "s"},        {"ms", "ms"},
    {"min", "min"},    {"bar", "bars"},
    {"beat", "beats"}, {"frame", "frames"},
    {"m", "m"},        {"cm", "cm"},
    {"mm", "mm"},      {"km", "km"},
    {"inch", "in"},    {"mile", "mi"},
    {"db", "dB"},      {"pc", "%"},
    {"coef", ""},      {"hz", "Hz"},
    {"khz", "kHz"},    {"mhz", "MHz"},
    {"bpm", "BPM"},    {"oct", "oct"},
    {"cent", "ct"},    {"semitone12TET", "semi"},
    {"degree", "deg"}, {"midiNote", "note"},
}};

/// A node lilv returned for the caller to free, freed when it goes.
class OwnedNode {
public:
    explicit OwnedNode(LilvNode* node) : node_(node) {}
    ~OwnedNode() { lilv_node_free(node_); }
    OwnedNode(const OwnedNode&) = delete;
    OwnedNode& operator=(const OwnedNode&) = delete;
    const LilvNode* get() const { return node_; }

private:
    LilvNode* node_;
};

} // namespace

std::string unit_symbol(const host::World& world, const LilvNode* unit) {
    if (unit == nullptr)
        return {};
    if (lilv_node_is_uri(unit) || lilv_node_is_blank(unit)) {
        const OwnedNode property(lilv_new_uri(world.lilv(), kUnitsSymbol));
        const OwnedNode symbol(lilv_world_get(world.lilv(), unit, property.get(), nullptr));
        if (symbol.get() != nullptr && lilv_node_is_string(symbol.get()))
            return host::node_text(symbol.get());
    }
    if (!lilv_node_is_uri(unit))
        return {};
    const std::string uri = host::node_text(unit);
    const std::string_view prefix = kUnitsPrefix;
    if (uri.rfind(prefix, 0) != 0)
        return {};
    const std::string_view name = std::string_view(uri).substr(prefix.size());
    for (const auto& [unit_name, symbol] : kUnitSymbols)
        if (unit_name == name)
            return std::string(symbol);
    return {};
}

std::vector<ui::ControlPort> describe_controls(const host::World& world, const LilvPlugin* plugin) {
    const OwnedNode unit_property(lilv_new_uri(world.lilv(), kUnitsUnit));
    const OwnedNode trigger(lilv_new_uri(world.lilv(), kTrigger));
    std::vector<ui::ControlPort> ports;
    for (const host::PortInfo& info : host::describe_ports(world, plugin)) {
        if (info.kind != host::PortKind::control || info.free_wheeling)
            continue; // the host sets free-wheeling, not the musician
        ui::ControlPort port;
        port.index = info.index;
        port.symbol = info.symbol;
        port.name = info.name;
        port.output = info.is_output();
        port.minimum = info.minimum;
        port.maximum = info.maximum;
        port.default_value = info.default_value;
        port.toggled = info.toggled;
        port.integer = info.integer;
        port.enumeration = info.enumeration;
        for (const host::ScalePoint& point : info.scale_points)
            port.scale_points.push_back({point.value, point.label});
        const LilvPort* lilv_port = lilv_plugin_get_port_by_index(plugin, info.index);
        port.trigger = lilv_port_has_property(plugin, lilv_port, trigger.get());
        const OwnedNode unit(lilv_port_get(plugin, lilv_port, unit_property.get()));
        port.unit = unit_symbol(world, unit.get());
        ports.push_back(std::move(port));
    }
    return ports;
}

} // namespace duet::window
