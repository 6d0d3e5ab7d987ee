#pragma once

#include "engine/rehearsal.hpp"
#include "engine/session.hpp"
#include "engine/take.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace duet::engine {

/// The bundled demo melody (Ode to Joy): $DUET_RESOURCES/melodies/..., else the source tree's.
std::filesystem::path default_demo_melody();

/// The demo session, built in code: the player plays `melody` into the accompanist as a person
/// might (a gentle drift of ±4 % over 8 bars and 12 ms of onset jitter, seed 7), whose cues go to
/// the robot in simulation mode; the arm's keys sound through the synth and are measured by the
/// meter against the melody (ArmLink). The accompanist's tempo prior and the meter's grid follow
/// the melody's written tempo.
/// `suffix` is appended to every client name (tests run several servers at once).
Session demo_session(const std::filesystem::path& melody, const std::string& suffix = {});

/// A new session, for a pianist at a keyboard: the accompanist, the robot in simulation and the
/// meter, the synth sounding the chords, and the first hardware MIDI input connected to the
/// accompanist and the meter; no player. Its tempo prior is the accompanist's default.
Session new_session(const std::string& suffix = {});

/// How long to play a rehearsal headless.
struct PlayOptions {
    /// Stop after this many seconds; 0: when the player has finished and the last chord has
    /// sounded (two bars after the melody's end), or never without a player.
    double seconds = 0.0;
    /// Play the melody again after each end, in tempo: a bar's rest after its last bar
    /// (Rehearsal::next_playback); no playback begins once `seconds` are up, and the run
    /// ends two bars after the end of the one playing (its last chord), as without a loop. With
    /// `seconds` 0, until `stop`.
    bool loop = false;
    /// Record the take (what feeds the accompanist, and its chords) and write it here; empty: no
    /// take. Without a player the take starts when the run does.
    std::filesystem::path take_dir;
};

/// When a headless run's player plays again and when the run ends, as PlayOptions says: after a
/// playback, with `loop`, the next playback, which the caller books in tempo
/// (Rehearsal::next_playback: a bar's rest after the last bar) unless it would begin once the
/// seconds are up; otherwise two bars for the last chord and the end. Without `loop`, a run with
/// seconds ends when they are up, wherever the player is (the caller checks; step() then only
/// waits). Polled by one thread.
class PlaybackLoop {
public:
    enum class Step { wait, start_again, end };

    PlaybackLoop(bool loop, double seconds) : loop_(loop), seconds_(seconds) {}
    /// Call just before asking `player` to start: its end counts only once that start is taken.
    void starting(const jack::MidiPlayer& player);
    /// What to do now, `elapsed` seconds into the run, with bars of `bar` seconds; `next_in` tells
    /// how far from now the next playback would begin (asked once the playback has finished).
    Step step(const jack::MidiPlayer& player, double bar, double elapsed,
              const std::function<double()>& next_in);
    /// step() for `rehearsal`'s player, which it must have; on start_again, also books the next
    /// playback in tempo (Rehearsal::next_playback).
    Step poll(Rehearsal& rehearsal, double elapsed);

private:
    using Clock = std::chrono::steady_clock;
    bool loop_;
    double seconds_;
    std::uint32_t wanted_ = 0; ///< the player's playbacks once the latest start is taken up
    std::optional<Clock::time_point> finished_at_;
};

/// What a headless run did.
struct PlayResult {
    bool completed = false; ///< false when the server went away
    std::string problem;    ///< why not
    bool take_written = false;
    TakeFiles files;
    RecordedTake take;
    /// The take recorders' process callbacks (empty without a take).
    std::vector<std::pair<std::string, jack::ProcessTiming>> recorder_timings;
};

/// Runs an open rehearsal headless: starts the player (when there is one), waits as `options`
/// says, watching the server, and writes the take. `stop` (may be null) is polled: when it turns
/// true the run ends early (SIGINT).
PlayResult play_headless(Rehearsal& rehearsal, const PlayOptions& options,
                         const volatile bool* stop = nullptr);

} // namespace duet::engine
