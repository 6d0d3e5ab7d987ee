#pragma once
// What opening a session does to its plugins and its patch, whichever backend runs it (JACK in
// Rehearsal, offline in OfflineRehearsal).
#include "engine/session.hpp"
#include "host/instance.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace duet::engine {

/// Applies a session's entry to its new instance: the state, then the controls (naming the
/// plugin and control in a HostError when one does not apply), then bypass, then the robot's
/// mode from the session (`robot_mode`, for the robot plugin only).
void apply_entry(host::Instance& instance, const PluginEntry& entry, const std::string& robot_mode);

/// The output control values of `instance` by symbol (the meter's readings, the accompanist's
/// bar and chord).
std::map<std::string, float> control_outputs(const host::Instance& instance);
/// The input control values of `instance` by symbol (the settings it plays with: the
/// accompanist's lead, key, model ...), without the host's own lv2:freeWheeling port.
std::map<std::string, float> control_inputs(const host::Instance& instance);

/// The session's parts by their clients' names ("" for a part the session lacks).
struct PatchClients {
    std::string accompanist, robot, meter;
    std::string player_port; ///< the player's MIDI out ("Duet Player:midi_out"), or ""
};

/// The default connections between a session's parts (see Rehearsal):
///   player → accompanist:melody_in, meter:human_in;
///   accompanist:cue_out → robot:cue_in.
std::vector<Connection> default_connections(const PatchClients& clients);

/// "client:symbol", a port's full name on JACK and in an offline graph.
inline std::string port_name(const std::string& client, const char* symbol) {
    return client + ":" + symbol;
}

} // namespace duet::engine
