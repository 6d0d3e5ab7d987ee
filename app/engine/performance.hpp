#pragma once

#include "engine/session.hpp"
#include "midi/note.hpp"

#include <filesystem>
#include <vector>

namespace duet::engine {

/// What the built-in player plays: the session's melody, bent by its drift and jitter.
struct Performance {
    std::filesystem::path melody_path;
    /// The notes, in seconds from the player's start (the first onset at 0), channel 1.
    std::vector<midi::Note> notes;
    double bpm = 90.0;     ///< the melody's written tempo
    int beats_per_bar = 4; ///< and meter
    /// From one playback's start to the next when the melody is played again, s: its whole
    /// bars and a bar's rest at the written tempo.
    double loop_period = 0.0;

    /// The melody's written bar, s.
    double bar_seconds() const { return 60.0 / bpm * beats_per_bar; }
};

/// The performance of `player` with its melody read from `melody_path` (a Standard MIDI File or
/// a Duet score text). Throws score::MelodyError (naming the file) when it cannot be read.
Performance perform(const PlayerSettings& player, const std::filesystem::path& melody_path);

} // namespace duet::engine
