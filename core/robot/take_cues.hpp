#pragma once

#include "robot/take_simulation.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace duet::robot {

/// A take file (take.json, as `duet-cli render` and a live take write it) that cannot be read or
/// holds no usable cues. what() is "<source>: <problem>".
class TakeCuesError : public std::runtime_error {
public:
    TakeCuesError(const std::string& source, const std::string& problem);
};

/// The cue stream a take implies: every stroke the partner sounded (`strokes[]`: `time`, s, and
/// `keys`, MIDI notes; the arm's keys, or the chords without an arm) must sound at its time as the
/// triad its keys make, and its cue reached the robot the accompanist's lead earlier
/// (`accompanist_controls.lead`, the lead it played with).
struct TakeCues {
    double lead = 0.0;
    std::vector<TimedCue> cues; ///< in time order
    /// Strokes whose keys make none of the seven triads of C (the arm plays none: its plugin
    /// drops such a cue), left out of `cues`.
    std::size_t not_triads = 0;
};

/// Reads the cues from a take's JSON text. Throws TakeCuesError for text that is not JSON, a
/// missing or mistyped `accompanist_controls.lead` or `strokes`, a stroke whose `time` or `keys`
/// is missing or mistyped (a key outside 0..127), a time or lead that is not finite or is
/// negative, times out of order, or more than 100,000 strokes. Unknown fields are ignored (the
/// take holds much else).
TakeCues parse_take_cues(std::string_view text, const std::string& source);
/// parse_take_cues() of a file; TakeCuesError also when it cannot be read or is over 64 MiB.
TakeCues read_take_cues(const std::filesystem::path& path);

} // namespace duet::robot
