#include "window/instance_surface.hpp"

#include "host/host_error.hpp"
#include "window/control_ports.hpp"

#include <exception>

namespace duet::window {

InstanceSurface::InstanceSurface(host::World& world, host::JackInstance& instance)
    : instance_(instance), ports_(describe_controls(world, world.plugin(instance.uri()))),
      presets_(instance.presets()) {}

bool InstanceSurface::set_control(std::uint32_t index, float value) {
    try {
        instance_.set_control(index, value);
        return true;
    } catch (const std::exception& e) {
        last_error_ = e.what();
        return false;
    }
}

float InstanceSurface::control(std::uint32_t index) const {
    try {
        return instance_.control(index);
    } catch (const host::HostError&) {
        return 0.0f; // not a control port: the widgets only ask for the ports they were given
    }
}

std::vector<std::string> InstanceSurface::presets() const {
    std::vector<std::string> labels;
    labels.reserve(presets_.size());
    for (const host::PresetInfo& preset : presets_)
        labels.push_back(preset.label);
    return labels;
}

bool InstanceSurface::load_preset(std::size_t i) {
    if (i >= presets_.size()) {
        last_error_ = "no preset " + std::to_string(i);
        return false;
    }
    try {
        instance_.load_preset(presets_[i].uri);
        return true;
    } catch (const std::exception& e) {
        last_error_ = e.what();
        return false;
    }
}

} // namespace duet::window
