#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace duet::ui {

/// A labelled value of a control port (lv2:scalePoint).
struct ControlScalePoint {
    float value = 0.0f;
    std::string label;
};

/// One control port of a plugin, as the widgets need to know it: what to show and what may be
/// asked of it. Mirrors what an LV2 host reads from the plugin's description, without depending
/// on the host.
struct ControlPort {
    std::uint32_t index = 0; ///< the plugin's port index (what set_control() and control() take)
    std::string symbol;
    std::string name;
    bool output = false;                         ///< a control output (read-only indicator)
    float minimum = 0.0f;                        ///< lv2:minimum
    float maximum = 1.0f;                        ///< lv2:maximum
    float default_value = 0.0f;                  ///< lv2:default
    bool toggled = false;                        ///< lv2:toggled
    bool trigger = false;                        ///< pprops:trigger (a toggled port pulsed high)
    bool integer = false;                        ///< lv2:integer
    bool enumeration = false;                    ///< lv2:enumeration
    std::vector<ControlScalePoint> scale_points; ///< sorted by value
    std::string unit;                            ///< the unit's symbol ("s", "BPM"), empty if none

    bool is_input() const { return !output; }
    /// The label of the scale point of `value` (nearest within half a step), or empty.
    std::string label_of(float value) const;
};

/// A parameter the plugin lets its host set (an LV2 patch:writable property: the robot's
/// address), as the widgets edit it. Its value travels as text (see ControlSurface::parameter).
struct ControlParameter {
    enum class Kind { text, integer, number, toggle };
    std::string uri;
    std::string label;
    std::string comment;
    Kind kind = Kind::text;
    double minimum = -2147483648.0; ///< of a number, when the plugin gives none: an int's range
    double maximum = 2147483647.0;
};

/// What a widget may see and ask of one running plugin: its control ports, their current values,
/// new input values, and its presets. Implemented by the application over its plugin host (an
/// LV2 instance); the widgets know nothing of the host, and tests drive them through a fake.
///
/// Called from the GUI thread only, and never blocks: set_control() queues, control() reads the
/// latest value published.
class ControlSurface {
public:
    virtual ~ControlSurface() = default;

    /// The plugin's name, for a title.
    virtual std::string name() const = 0;
    /// The plugin's control ports, inputs and outputs, by rising index.
    virtual const std::vector<ControlPort>& ports() const = 0;
    /// Asks for input control port `index` to take `value`; false when the change was refused
    /// (not an input control port, or the plugin is not taking changes now).
    virtual bool set_control(std::uint32_t index, float value) = 0;
    /// The latest value of control port `index`: for inputs the last value set, for outputs what
    /// the plugin last wrote.
    virtual float control(std::uint32_t index) const = 0;
    /// Whether every change set so far has reached the plugin (a trigger may then drop again).
    virtual bool changes_applied() const { return true; }

    /// The plugin's parameters, and their values as text: a string as it is, a number in the C
    /// locale, a toggle "1" or "0"; empty when the plugin holds none. set_parameter() asks for
    /// parameter `i` to take `text`; false when it was refused (it does not read as the
    /// parameter's kind, is out of range, or the plugin is not taking changes now).
    virtual const std::vector<ControlParameter>& parameters() const;
    virtual std::string parameter(std::size_t /*i*/) const { return {}; }
    virtual bool set_parameter(std::size_t /*i*/, const std::string& /*text*/) { return false; }

    /// The plugin's preset labels (empty: it has none), and loading preset `i` of them; false
    /// when it could not be loaded. Input values then read back through control().
    virtual std::vector<std::string> presets() const { return {}; }
    virtual bool load_preset(std::size_t /*i*/) { return false; }

    /// Bypass: whether the surface can bypass the plugin (the host stops running it and silences
    /// its outputs), whether it is bypassed, and asking for it.
    virtual bool can_bypass() const { return false; }
    virtual bool bypassed() const { return false; }
    virtual void set_bypassed(bool /*bypassed*/) {}

    /// The port of symbol `symbol`, or nullptr.
    const ControlPort* find(std::string_view symbol) const;
};

} // namespace duet::ui
