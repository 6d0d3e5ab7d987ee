#include "engine/session_plugins.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "host/host_error.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "robot.lv2/robot_uris.hpp"

namespace duet::engine {

namespace acc = duet::plugins::accompanist;
namespace met = duet::plugins::meter;
namespace rob = duet::plugins::robot;

void apply_entry(host::Instance& instance, const PluginEntry& entry,
                 const std::string& robot_mode) {
    if (!entry.state.empty())
        instance.restore_state(entry.state);
    for (const auto& [symbol, value] : entry.controls) {
        try {
            instance.set_control(symbol, value);
        } catch (const host::HostError& e) {
            throw host::HostError("session: plugin '" + entry.name + "', control '" + symbol +
                                  "': " + e.what());
        }
    }
    instance.set_bypassed(entry.bypassed);
    if (entry.uri == rob::uris::plugin)
        instance.set_control(rob::symbols::mode, robot_mode_value(robot_mode));
}

namespace {

std::map<std::string, float> controls_where(const host::Instance& instance,
                                            bool (*wanted)(const host::PortInfo&)) {
    std::map<std::string, float> values;
    for (const host::PortInfo& port : instance.ports())
        if (port.kind == host::PortKind::control && wanted(port))
            values[port.symbol] = instance.control(port.index);
    return values;
}

} // namespace

std::map<std::string, float> control_outputs(const host::Instance& instance) {
    return controls_where(instance, [](const host::PortInfo& p) { return p.is_output(); });
}

std::map<std::string, float> control_inputs(const host::Instance& instance) {
    return controls_where(instance,
                          [](const host::PortInfo& p) { return p.is_input() && !p.free_wheeling; });
}

std::vector<Connection> default_connections(const PatchClients& c) {
    std::vector<Connection> out;
    if (!c.player_port.empty() && !c.accompanist.empty())
        out.push_back({c.player_port, port_name(c.accompanist, acc::symbols::melody_in)});
    if (!c.accompanist.empty() && !c.robot.empty())
        out.push_back({port_name(c.accompanist, acc::symbols::cue_out),
                       port_name(c.robot, rob::symbols::cue_in)});
    if (!c.meter.empty() && !c.player_port.empty())
        out.push_back({c.player_port, port_name(c.meter, met::symbols::human_in)});
    return out;
}

} // namespace duet::engine
