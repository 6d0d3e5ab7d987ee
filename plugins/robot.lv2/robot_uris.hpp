#pragma once

// The Duet Robot's public vocabulary, for hosts and tests: the plugin's URI, its port symbols (the
// JACK port names under jalv), the values of its enumerated controls, and the properties it keeps
// in LV2 state and accepts as patch:Set on cue_in. Self-contained: no LV2 or Duet header needed.
//
// State (state:interface), besides the control ports the host saves itself:
//   stateVersion   atom:Int, state_version below
//   host           atom:String, the robot controller's address (robot mode)
//   rtdePort       atom:Int, its RTDE port (30004)
//   scriptPort     atom:Int, the port the control program is sent to (30002 or 30003)
//   dashboardPort  atom:Int, its dashboard port (29999)
//   keyboard       atom:String, the keyboard calibration as a keyboard file's JSON
//                  (robot::serialize_keyboard: geometry, reference chord, root and pose, chord
//                  placement); restoring one restarts the arm's control thread with it
// The four address properties may be set while running with a patch:Set message on cue_in (a new
// address reconnects in robot mode).

namespace duet::plugins::robot {

namespace uris {
inline constexpr const char* plugin = "http://duet-music.org/plugins/robot";

inline constexpr const char* stateVersion = "http://duet-music.org/plugins/robot#stateVersion";
inline constexpr const char* host = "http://duet-music.org/plugins/robot#host";
inline constexpr const char* rtdePort = "http://duet-music.org/plugins/robot#rtdePort";
inline constexpr const char* scriptPort = "http://duet-music.org/plugins/robot#scriptPort";
inline constexpr const char* dashboardPort = "http://duet-music.org/plugins/robot#dashboardPort";
inline constexpr const char* keyboard = "http://duet-music.org/plugins/robot#keyboard";
} // namespace uris

/// The version of the state properties this build writes.
inline constexpr int state_version = 1;

/// The arm's description inside the bundle.
inline constexpr const char* urdf_file = "ur5.urdf";

/// Port symbols (stable across versions).
namespace symbols {
inline constexpr const char* cue_in = "cue_in";
inline constexpr const char* keys_out = "keys_out";
inline constexpr const char* mode = "mode";
inline constexpr const char* controller = "controller";
inline constexpr const char* cue_lead = "cue_lead";
inline constexpr const char* emergency_stop = "emergency_stop";
inline constexpr const char* reset = "reset";
inline constexpr const char* auto_reconnect = "auto_reconnect";
inline constexpr const char* channel = "channel";
inline constexpr const char* status = "status";
inline constexpr const char* lead = "lead";
inline constexpr const char* joint_1 = "joint_1"; ///< joint_1 .. joint_6 follow in order
inline constexpr const char* cues = "cues";
inline constexpr const char* cues_dropped = "cues_dropped";
inline constexpr const char* late_cues = "late_cues";
inline constexpr const char* connections = "connections";
inline constexpr const char* lookahead = "lookahead";
inline constexpr const char* gain = "gain";
inline constexpr const char* free_wheeling = "free_wheeling";
inline constexpr const char* late_keys = "late_keys";
inline constexpr const char* retimes = "retimes";
inline constexpr const char* late_retimes = "late_retimes";
} // namespace symbols

/// Values of the `mode` control (arm::ArmMode).
namespace modes {
inline constexpr float simulation = 0.0f;
inline constexpr float emulator = 1.0f;
inline constexpr float robot = 2.0f;
} // namespace modes

/// Values of the `status` output (arm::LinkState): 0 starting, 1 running, 2 connecting,
/// 3 reconnecting, 4 disconnected, 5 protective stop, 6 emergency stop, 7 fault.
namespace statuses {
inline constexpr float starting = 0.0f;
inline constexpr float running = 1.0f;
inline constexpr float connecting = 2.0f;
inline constexpr float reconnecting = 3.0f;
inline constexpr float disconnected = 4.0f;
inline constexpr float protective_stop = 5.0f;
inline constexpr float emergency_stop = 6.0f;
inline constexpr float fault = 7.0f;
} // namespace statuses

} // namespace duet::plugins::robot
