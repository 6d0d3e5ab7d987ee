#pragma once

#include "accompanist.lv2/bar_report_reader.hpp"
#include "engine/arm_link.hpp"
#include "engine/performance.hpp"
#include "engine/server.hpp"
#include "engine/session.hpp"
#include "engine/session_plugins.hpp"
#include "engine/synth_client.hpp"
#include "host/jack_instance.hpp"
#include "host/world.hpp"
#include "jack/client.hpp"
#include "jack/midi_player.hpp"
#include "meter.lv2/bar_message_reader.hpp"
#include "midi/note.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace duet::engine {

/// How to open a session.
struct RehearsalOptions {
    ServerOptions server;
    /// The LV2 search path; empty: duet::paths::lv2_path() (the program's own bundles first, or
    /// $LV2_PATH when set, or lilv's default path).
    std::optional<std::string> lv2_path;
    /// The folder relative paths in the session (the melody, the soundfont) are taken from.
    std::filesystem::path base_dir;
    /// Also make the default connections between the session's parts (see Rehearsal).
    bool default_connections = true;
    /// Appended to the names of the engine's own helper clients (the graph observer, the take
    /// recorders), so that tests on several servers at once do not share client names.
    std::string helper_suffix;
    Say say; ///< progress and warnings for the user; empty: quiet
};

/// The rehearsal engine: one open session on a JACK server.
///
/// Opening (the constructor) starts or joins the server, instantiates the session's plugins (each
/// its own JACK client, named as the session says) and restores their state and controls, opens
/// the built-in synth and player when the session enables them, then makes the session's
/// connections and, with default_connections, the default ones:
///   player:midi_out → accompanist:melody_in, meter:human_in
///   accompanist:cue_out → robot:cue_in
///   synth:out_L/out_R → the first two playback ports (synth.connect_to_playback)
///   first hardware MIDI capture port → accompanist:melody_in, meter:human_in
///     (keyboard.auto_connect)
/// (the accompanist, robot and meter being the first plugins of those URIs). What feeds the
/// synth and the meter's partner_in, and the accompanist's lead, follow the arm (ArmLink): the
/// chords without an active arm, the arm's keys in simulation or emulator mode, the piano's MIDI
/// out in robot mode; poll() keeps them so as the session changes. A connection whose
/// ports do not exist (a keyboard that is not plugged in) is reported through `say` and skipped;
/// anything else that fails (a plugin that is not installed, a state that does not apply, a
/// control the plugin does not have, no soundfont) throws, and then nothing is left open: no
/// JACK client, no instance (a server it started is stopped again).
///
/// Threads: one non-real-time thread (the GUI's, or the headless loop) uses a Rehearsal.
class Rehearsal {
public:
    Rehearsal(const Session& session, RehearsalOptions options);
    ~Rehearsal();
    Rehearsal(const Rehearsal&) = delete;
    Rehearsal& operator=(const Rehearsal&) = delete;

    Server& server() { return *server_; }
    host::World& world() { return *world_; }

    /// The plugin instances in session order.
    const std::vector<std::unique_ptr<host::JackInstance>>& plugins() const { return plugins_; }
    /// The first instance of plugin `uri`, or nullptr.
    host::JackInstance* find_plugin(const std::string& uri) const;
    host::JackInstance* accompanist() const;
    host::JackInstance* robot() const;
    host::JackInstance* meter() const;
    /// The built-in synth and player, or nullptr when the session disables them.
    SynthClient* synth() const { return synth_.get(); }
    jack::MidiPlayer* player() const { return player_.get(); }

    /// The player's performance (the melody after drift and jitter), in seconds from the
    /// player's start frame, and the melody's written tempo and meter.
    const std::vector<midi::Note>& performance() const { return played_.notes; }
    double melody_bpm() const { return played_.bpm; }
    int beats_per_bar() const { return played_.beats_per_bar; }
    /// The melody's written bar, s.
    double bar_seconds() const { return played_.bar_seconds(); }
    /// Where the melody came from, as resolved.
    const std::filesystem::path& melody_path() const { return played_.melody_path; }

    /// Starts the player `delay` seconds from now; returns the start frame. Throws
    /// std::logic_error without a player.
    jack_nframes_t start_player(double delay = 0.5);
    /// From one playback's start to the next when the melody is played again, s: its whole bars
    /// and a bar's rest at the written tempo. A loop's playbacks start on the bar lines of the
    /// written tempo, the grid the meter counts, whatever the player's drift: the rest takes up
    /// the difference, as a player counting the rest does.
    double loop_period() const { return played_.loop_period; }
    /// How long each of the session's clients (plugins, synth, player) took in its process
    /// callbacks, by client name.
    std::vector<std::pair<std::string, jack::ProcessTiming>> process_timings() const;
    /// Where the melody's next playback in a loop begins, in tempo.
    struct NextPlayback {
        jack_nframes_t frame = 0; ///< its start frame
        double in_seconds = 0.0;  ///< how far ahead of now that is
    };
    /// One loop_period() after the latest playback began (the first bar line after the rest), or,
    /// when that moment has passed, the next bar line of the written tempo still ahead; without an
    /// earlier playback, half a second from now. Throws std::logic_error without a player, or
    /// JackError when the server is gone.
    NextPlayback next_playback() const;
    /// Starts the player at `frame` (a next_playback()). Throws as next_playback().
    void start_player_at(jack_nframes_t frame);

    /// The output control values of `instance` by symbol (the meter's readings, the
    /// accompanist's bar and chord).
    static std::map<std::string, float> outputs(const host::Instance& instance) {
        return control_outputs(instance);
    }

    /// The session as it is now: the plugins' input controls and state strings, the connections
    /// the server's graph has to or from the session's clients (sorted), and the settings the
    /// session was opened with (the robot's mode as its plugin's control says).
    Session capture() const;
    /// The connections to or from the session's clients, sorted.
    std::vector<Connection> connections() const;

    /// Leaves a helper client's connections out of capture() (a take recorder).
    void ignore_client(const std::string& client_name) { ignored_.insert(client_name); }
    const std::string& helper_suffix() const { return options_.helper_suffix; }
    const std::string& server_name() const { return options_.server.name; }
    /// The server's sample rate.
    jack_nframes_t sample_rate() const { return observer_->sample_rate(); }

    /// False once the server has shut down or dropped any of the session's clients;
    /// server_problem() then says why.
    bool server_alive() const;
    std::string server_problem() const;

    /// What the polling thread (the window's timer, the headless loop) calls: takes the
    /// plugins' messages (meter_messages()) and keeps the lead and the partner true to the arm
    /// (ArmLink::update); returns true when those changed.
    bool poll() {
        take_messages();
        return arm_link_.update();
    }
    /// poll(), saying the arm's new state through the options' `say` when it changed.
    void poll_and_say() {
        if (poll())
            say(arm_link_.describe());
    }
    /// The meter's messages taken so far (the latest `kKeptMessages`), stamped on the host's
    /// clock (JACK's frame time in 64 bits), in the order sent.
    const std::vector<plugins::meter::BarMessage>& meter_messages() const {
        return meter_messages_;
    }
    static constexpr std::size_t kKeptMessages = 100000;
    /// How many meter messages have been taken since the session opened (meter_messages() holds
    /// the latest of them): a reader keeps this count to find the ones it has not seen.
    std::uint64_t meter_messages_taken() const { return meter_messages_taken_; }
    /// The accompanist's decisions taken so far (the latest `kKeptMessages`), stamped on the
    /// host's clock, in the order made.
    const std::vector<plugins::accompanist::BarDecision>& accompanist_reports() const {
        return accompanist_reports_;
    }
    /// How many of the accompanist's decisions have been taken since the session opened.
    std::uint64_t accompanist_reports_taken() const { return accompanist_reports_taken_; }
    const ArmLink& arm_link() const { return arm_link_; }
    /// The real piano's MIDI output, measured as the partner in robot mode (the session's
    /// robot.piano_port); saved by capture().
    const std::string& piano_port() const { return session_.robot.piano_port; }
    void set_piano_port(const std::string& port) { session_.robot.piano_port = port; }
    /// The MIDI output ports of clients other than the session's and the engine's own (a
    /// keyboard, a piano), sorted.
    std::vector<std::string> foreign_midi_outputs() const;
    /// The engine's own client, which watches and edits the graph.
    jack::Client& graph() const { return *observer_; }

    /// The connections that could not be made when opening, as "A -> B: why".
    const std::vector<std::string>& warnings() const { return warnings_; }

private:
    void open_plugins();
    /// Drains the plugins' atom outputs: the meter's into meter_messages_, the accompanist's into
    /// accompanist_reports_.
    void take_messages();
    void open_player();
    void connect_all();
    void try_connect(const std::string& source, const std::string& destination);
    void say(const std::string& line) const;
    std::vector<jack::Client*> clients() const;
    /// The JACK names of clients(): the session's own.
    std::set<std::string> client_names() const;
    std::filesystem::path resolve(const std::string& path) const;

    Session session_;
    RehearsalOptions options_;
    std::unique_ptr<Server> server_;
    std::unique_ptr<host::World> world_;
    std::unique_ptr<jack::Client> observer_;
    std::vector<std::unique_ptr<host::JackInstance>> plugins_;
    std::unique_ptr<SynthClient> synth_;
    std::unique_ptr<jack::MidiPlayer> player_;
    Performance played_; ///< the player's, when the session has one
    std::vector<plugins::meter::BarMessage> meter_messages_;
    std::uint64_t meter_messages_taken_ = 0;
    std::unique_ptr<plugins::meter::BarMessageReader> message_reader_;
    std::vector<plugins::accompanist::BarDecision> accompanist_reports_;
    std::uint64_t accompanist_reports_taken_ = 0;
    std::unique_ptr<plugins::accompanist::BarReportReader> report_reader_;
    std::set<std::string> ignored_;
    std::vector<std::string> warnings_;
    ArmLink arm_link_{*this};
};

/// The URIs of the project's plugins.
inline constexpr const char* accompanist_uri = "http://duet-music.org/plugins/accompanist";
inline constexpr const char* robot_uri = "http://duet-music.org/plugins/robot";
inline constexpr const char* meter_uri = "http://duet-music.org/plugins/meter";

} // namespace duet::engine
