#pragma once

#include <cstdint>

namespace duet::plugins::robot {

/// The robot plugin's ports, as numbered by lv2:index in robot.ttl.
enum PortIndex : std::uint32_t {
    port_cue_in = 0,     ///< atom:Sequence in: the accompanist's cues (MIDI), and patch:Set
    port_keys_out,       ///< atom:Sequence of MIDI out: the notes the hand strikes
    port_mode,           ///< control in: modes::simulation, emulator or robot
    port_controller,     ///< control in: 125 (CB3) or 500 (e-Series) Hz, simulation and emulator
    port_cue_lead,       ///< control in: s each cue precedes its sound (the accompanist's lead)
    port_emergency_stop, ///< control in: toggle, stops the arm while on
    port_reset,          ///< control in: trigger, clears a fault or reconnects now
    port_auto_reconnect, ///< control in: toggle, retry lost connections by itself
    port_channel,        ///< control in: keys_out's MIDI channel 1..16
    port_status,         ///< control out: statuses::
    port_lead,           ///< control out: s, the cue lead the accompanist must give
    port_joint_1,        ///< control out: rad, the base joint; joint_2 .. joint_6 follow
    port_joint_6 = port_joint_1 + 5,
    port_cues,          ///< control out: cues planned
    port_cues_dropped,  ///< control out: cues refused (not running, not a playable chord)
    port_late_cues,     ///< control out: cues that came with less than the required lead
    port_connections,   ///< control out: connections made to a controller
    port_lookahead,     ///< control in: servoj's lookahead_time, s
    port_gain,          ///< control in: servoj's gain
    port_free_wheeling, ///< control in (lv2:freeWheeling): 1 while the host runs faster than real
                        ///< time
    port_late_keys,     ///< control out: keys the arm's thread computed too late for their period
    port_retimes,       ///< control out: retimes that moved their stroke
    port_late_retimes,  ///< control out: retimes too late for their stroke, or naming none
    port_count
};

} // namespace duet::plugins::robot
