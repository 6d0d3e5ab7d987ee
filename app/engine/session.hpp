#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace duet::engine {

/// A session file that could not be read or written. what() names the file and the problem.
class SessionError : public std::runtime_error {
public:
    SessionError(const std::string& source, const std::string& problem);
    const std::string& source() const { return source_; }
    const std::string& problem() const { return problem_; }

private:
    std::string source_;
    std::string problem_;
};

/// One LV2 plugin instance of a session.
struct PluginEntry {
    std::string uri;  ///< the plugin's URI
    std::string name; ///< the instance's JACK client name ("Duet Accompanist")
    /// Input control values by port symbol, applied after the state.
    std::map<std::string, float> controls;
    /// The instance's state in Turtle (JackInstance::save_state), empty for none. The robot
    /// plugin keeps its controller's address here.
    std::string state;
    /// Bypassed: the host does not run it (JackInstance::set_bypassed).
    bool bypassed = false;

    friend bool operator==(const PluginEntry&, const PluginEntry&) = default;
};

/// One JACK connection, by full port names ("client:port").
struct Connection {
    std::string source;      ///< an output port
    std::string destination; ///< an input port

    friend bool operator==(const Connection&, const Connection&) = default;
    friend auto operator<=>(const Connection&, const Connection&) = default;
};

/// The built-in player: a MIDI melody played as a stand-in human.
struct PlayerSettings {
    bool enabled = false;
    std::string client_name = "Duet Player";
    std::string melody; ///< a Standard MIDI File or a Duet score text; relative to the session
    double drift = 0.0; ///< tempo swings by +-drift (0.2: 20 %) ...
    double drift_period_bars = 8.0; ///< ... over a sine of this many bars
    double jitter = 0.0;            ///< Gaussian onset jitter, sd in seconds
    std::uint32_t seed = 1;         ///< jitter seed
    double accelerate_at_bar = 0.0; ///< from this bar on (1-based, 6.5: mid-bar 6; 0: never) ...
    double accelerate_by = 0.0;     ///< ... the tempo is suddenly this much faster (-0.3: slower)

    friend bool operator==(const PlayerSettings&, const PlayerSettings&) = default;
};

/// The built-in synth.
struct SynthSettings {
    bool enabled = true;
    std::string client_name = "Duet Synth";
    std::string soundfont;           ///< empty: the system's General MIDI soundfont
    bool connect_to_playback = true; ///< out_L/out_R to the first two playback ports

    friend bool operator==(const SynthSettings&, const SynthSettings&) = default;
};

/// The robot: which mode its plugin runs in. Its controller's address is in the plugin's state.
struct RobotSettings {
    std::string mode = "simulation"; ///< "simulation", "emulator" or "robot"
    /// In robot mode the real piano sounds: its MIDI output ("client:port") is the partner the
    /// meter measures. Empty: none named yet.
    std::string piano_port;

    friend bool operator==(const RobotSettings&, const RobotSettings&) = default;
};

/// The keyboard: whether the first hardware MIDI input is connected to the accompanist.
struct KeyboardSettings {
    bool auto_connect = false;
    std::string port; ///< a capture port to use instead of the first hardware one; empty: first

    friend bool operator==(const KeyboardSettings&, const KeyboardSettings&) = default;
};

/// A rehearsal session: what Rehearsal opens and captures, and what a session file holds (JSON).
///
/// File format (version 1): an object with "format": "duet-session", "version": 1, "plugins"
/// (array of {"uri", "name", "controls": {symbol: number}, "state": string, "bypassed": bool}),
/// "connections" (array of {"source", "destination"}), "player", "synth", "robot", "keyboard"
/// (objects with the fields of the structs of those names). Every field is required and typed,
/// except a plugin's "bypassed" (false when absent: files written before it), the robot's
/// "piano_port" (empty when absent) and the player's "accelerate_at_bar" and "accelerate_by" (0,
/// no sudden change, when absent); unknown fields are ignored.
struct Session {
    static constexpr int format_version = 1;

    std::vector<PluginEntry> plugins;
    std::vector<Connection> connections;
    PlayerSettings player;
    SynthSettings synth;
    RobotSettings robot;
    KeyboardSettings keyboard;

    friend bool operator==(const Session&, const Session&) = default;

    /// Parses and validates a session document completely; `source` names it in errors. Throws
    /// SessionError for text that is not JSON, a document of another format, one from a newer
    /// format version, or a field that is missing or of the wrong type (naming the field, e.g.
    /// "plugins[1].controls.tempo: expected a number, found a string").
    static Session parse(std::string_view text, const std::string& source);
    /// Reads and parses the file at `path` (as parse, naming the file). Nothing of the session is
    /// used before the whole file has been validated.
    static Session load(const std::filesystem::path& path);

    /// The session as a JSON document (pretty-printed, ending in a newline).
    std::string dump() const;
    /// Writes dump() atomically: to a temporary file beside `path`, flushed, then renamed over
    /// it; on failure the old file is untouched. Throws SessionError naming the file.
    void save(const std::filesystem::path& path) const;
};

/// The robot modes' names and the robot plugin's `mode` control values.
float robot_mode_value(const std::string& mode);
std::string robot_mode_name(float value);

} // namespace duet::engine
