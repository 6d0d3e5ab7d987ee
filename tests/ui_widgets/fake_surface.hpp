#pragma once
// A ControlSurface without a plugin: ports given by the test (or read from a plugin's description
// by window::describe_controls), values in a map, every set_control() recorded.
#include "widgets/control_surface.hpp"

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace duet::ui::test {

class FakeSurface final : public ControlSurface {
public:
    explicit FakeSurface(std::vector<ControlPort> ports, std::string name = "Fake plugin")
        : ports_(std::move(ports)), name_(std::move(name)) {
        for (const ControlPort& port : ports_)
            values_[port.index] = port.default_value; // the minimum when none is given
    }

    std::string name() const override { return name_; }
    const std::vector<ControlPort>& ports() const override { return ports_; }
    bool set_control(std::uint32_t index, float value) override {
        const ControlPort* port = by_index(index);
        if (refuse || port == nullptr || port->output)
            return false;
        values_[index] = value;
        sets.emplace_back(port->symbol, value);
        return true;
    }
    float control(std::uint32_t index) const override {
        const auto found = values_.find(index);
        return found == values_.end() ? 0.0f : found->second;
    }
    bool changes_applied() const override { return applied; }
    std::vector<std::string> presets() const override {
        std::vector<std::string> labels;
        for (const auto& preset : presets_)
            labels.push_back(preset.first);
        return labels;
    }
    bool load_preset(std::size_t i) override {
        if (i >= presets_.size())
            return false;
        for (const auto& [symbol, value] : presets_[i].second)
            values_[index(symbol)] = value;
        return true;
    }

    const std::vector<ControlParameter>& parameters() const override { return parameters_; }
    std::string parameter(std::size_t i) const override {
        return i < parameter_values.size() ? parameter_values[i] : std::string();
    }
    bool set_parameter(std::size_t i, const std::string& text) override {
        if (refuse || i >= parameters_.size())
            return false;
        parameter_values[i] = text;
        parameter_sets.emplace_back(parameters_[i].uri, text);
        return true;
    }
    /// Adds a parameter holding `value`.
    void add_parameter(ControlParameter parameter, std::string value = {}) {
        parameters_.push_back(std::move(parameter));
        parameter_values.push_back(std::move(value));
    }

    bool can_bypass() const override { return bypassable; }
    bool bypassed() const override { return bypass; }
    void set_bypassed(bool on) override { bypass = on; }

    /// The value of port `symbol` (what the plugin would hold, or write for an output).
    float value(const std::string& symbol) const { return control(index(symbol)); }
    void write(const std::string& symbol, float value) { values_[index(symbol)] = value; }
    void add_preset(std::string label, std::vector<std::pair<std::string, float>> values) {
        presets_.emplace_back(std::move(label), std::move(values));
    }
    std::uint32_t index(const std::string& symbol) const {
        if (const ControlPort* port = find(symbol))
            return port->index;
        throw std::runtime_error("no port " + symbol);
    }

    std::vector<std::pair<std::string, float>> sets; ///< every accepted set_control, in order
    /// Every accepted set_parameter (URI, text), in order, and the values held, by index.
    std::vector<std::pair<std::string, std::string>> parameter_sets;
    std::vector<std::string> parameter_values;
    bool refuse = false;     ///< refuse every change
    bool bypassable = false; ///< whether it offers bypass
    bool bypass = false;     ///< whether it is bypassed
    bool applied = true;     ///< what changes_applied() says

private:
    const ControlPort* by_index(std::uint32_t index) const {
        for (const ControlPort& port : ports_)
            if (port.index == index)
                return &port;
        return nullptr;
    }

    std::vector<ControlPort> ports_;
    std::vector<ControlParameter> parameters_;
    std::string name_;
    std::map<std::uint32_t, float> values_;
    std::vector<std::pair<std::string, std::vector<std::pair<std::string, float>>>> presets_;
};

} // namespace duet::ui::test
