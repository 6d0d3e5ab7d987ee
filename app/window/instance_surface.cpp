#include "window/instance_surface.hpp"

#include "host/host_error.hpp"
#include "window/control_ports.hpp"

#include <exception>

namespace duet::window {

namespace {

ui::ControlParameter::Kind kind_of(host::ParameterType type) {
    switch (type) {
    case host::ParameterType::integer:
        return ui::ControlParameter::Kind::integer;
    case host::ParameterType::floating:
        return ui::ControlParameter::Kind::number;
    case host::ParameterType::boolean:
        return ui::ControlParameter::Kind::toggle;
    case host::ParameterType::string:
        break;
    }
    return ui::ControlParameter::Kind::text;
}

} // namespace

InstanceSurface::InstanceSurface(host::World& world, host::JackInstance& instance)
    : instance_(instance), ports_(describe_controls(world, world.plugin(instance.uri()))),
      presets_(instance.presets()) {
    for (const host::ParameterInfo& info : instance_.parameters()) {
        ui::ControlParameter p;
        p.uri = info.uri;
        p.label = info.label;
        p.comment = info.comment;
        p.kind = kind_of(info.type);
        if (info.minimum)
            p.minimum = *info.minimum;
        if (info.maximum)
            p.maximum = *info.maximum;
        parameters_.push_back(std::move(p));
    }
}

std::string InstanceSurface::parameter(std::size_t i) const {
    if (i >= parameters_.size())
        return {};
    const std::optional<host::ParameterValue> value = instance_.parameter(parameters_[i].uri);
    return value ? host::parameter_text(*value) : std::string();
}

bool InstanceSurface::set_parameter(std::size_t i, const std::string& text) {
    if (i >= parameters_.size()) {
        last_error_ = "no parameter " + std::to_string(i);
        return false;
    }
    const host::ParameterInfo& info = instance_.parameters()[i];
    const std::optional<host::ParameterValue> value = host::parameter_from_text(info, text);
    if (!value) {
        last_error_ = "'" + text + "' is not a value of " + info.label;
        return false;
    }
    try {
        instance_.set_parameter(info.uri, *value);
        return true;
    } catch (const std::exception& e) {
        last_error_ = e.what();
        return false;
    }
}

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
