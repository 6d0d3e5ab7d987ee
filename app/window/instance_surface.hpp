#pragma once

#include "host/jack_instance.hpp"
#include "host/world.hpp"
#include "widgets/control_surface.hpp"

#include <string>
#include <vector>

namespace duet::window {

/// A running plugin instance as the widgets see it (ui::ControlSurface): its control ports as
/// describe_controls() reads them from `world`; control values through the instance's lock-free
/// queue and atomics; its presets. Used from the GUI thread, which owns the world and the instance;
/// both must outlive the surface.
///
/// Parameters (patch:writable) go to the plugin as patch:Set and are read back from its state.
///
/// Never throws from set_control(), control(), set_parameter() or load_preset(): a refused change
/// (the control queue is full because the audio thread is not taking changes) or a preset that does
/// not load returns false and leaves its message in last_error().
class InstanceSurface final : public ui::ControlSurface {
public:
    InstanceSurface(host::World& world, host::JackInstance& instance);

    std::string name() const override { return instance_.name(); }
    const std::vector<ui::ControlPort>& ports() const override { return ports_; }
    bool set_control(std::uint32_t index, float value) override;
    float control(std::uint32_t index) const override;
    bool changes_applied() const override { return instance_.pending_control_changes() == 0; }
    const std::vector<ui::ControlParameter>& parameters() const override { return parameters_; }
    std::string parameter(std::size_t i) const override;
    bool set_parameter(std::size_t i, const std::string& text) override;
    std::vector<std::string> presets() const override;
    bool load_preset(std::size_t i) override;
    bool can_bypass() const override { return true; }
    bool bypassed() const override { return instance_.bypassed(); }
    void set_bypassed(bool bypassed) override { instance_.set_bypassed(bypassed); }

    host::JackInstance& instance() const { return instance_; }
    /// Why the last refused call failed; empty when none has.
    const std::string& last_error() const { return last_error_; }

private:
    host::JackInstance& instance_;
    std::vector<ui::ControlPort> ports_;
    std::vector<ui::ControlParameter> parameters_; ///< as instance_.parameters(), in order
    std::vector<host::PresetInfo> presets_;
    std::string last_error_;
};

} // namespace duet::window
