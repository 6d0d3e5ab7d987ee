#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <lilv/lilv.h>

namespace duet::host {

class World;

enum class PortDirection { input, output };

/// What a port carries. Atom ports are sequences; `PortInfo::midi` says whether they carry
/// midi:MidiEvent (and so get a JACK MIDI port).
enum class PortKind { control, audio, cv, atom, other };

/// A labelled value of a control port (lv2:scalePoint).
struct ScalePoint {
    float value = 0.0f;
    std::string label;
    friend bool operator==(const ScalePoint&, const ScalePoint&) = default;
};

/// One port of a plugin, as its TTL describes it.
struct PortInfo {
    std::uint32_t index = 0;
    std::string symbol;
    std::string name;
    PortDirection direction = PortDirection::input;
    PortKind kind = PortKind::other;
    bool midi = false;          ///< an atom port that supports midi:MidiEvent
    bool time_position = false; ///< an atom input that supports time:Position
    /// An atom input that takes patch:Message (the host's patch:Set of the plugin's parameters):
    /// one that supports patch:Message or is designated lv2:control.
    bool patch_messages = false;
    bool connection_optional = false; ///< lv2:connectionOptional
    /// A control input designated lv2:freeWheeling: the host sets it, 1 while it runs the plugin
    /// faster than real time (an offline render), and it is no setting of the user's.
    bool free_wheeling = false;
    float minimum = 0.0f;                 ///< lv2:minimum (0 when not given)
    float maximum = 1.0f;                 ///< lv2:maximum (1 when not given)
    float default_value = 0.0f;           ///< lv2:default, else the minimum, clamped into the range
    bool toggled = false;                 ///< lv2:toggled
    bool integer = false;                 ///< lv2:integer
    bool enumeration = false;             ///< lv2:enumeration
    std::vector<ScalePoint> scale_points; ///< sorted by value
    std::uint32_t minimum_size = 0;       ///< rsz:minimumSize of an atom port, 0 when not given

    bool is_input() const { return direction == PortDirection::input; }
    bool is_output() const { return direction == PortDirection::output; }
};

/// The plugin's ports by index (element i has index i). Throws HostError for a port that is
/// neither an input nor an output.
std::vector<PortInfo> describe_ports(const World& world, const LilvPlugin* plugin);

} // namespace duet::host
