#pragma once

#include "music/chord.hpp"

#include <cstdint>
#include <optional>

namespace duet::plugins::robot {

/// One frame's note-ons on the cue input, and the chord they make.
struct CueGroup {
    std::uint32_t frame = 0;
    std::optional<music::Chord> chord; ///< none: not one of the arm's triads
};

/// The C-major triad made of exactly the pitch classes in `mask` (bit p: pitch class p), if any.
std::optional<music::Chord> triad_of(std::uint16_t mask) noexcept;

/// Reads chords from a cue stream: the note-ons of one frame make one chord (the accompanist
/// sends a chord's notes together). The arm plays the seven triads of C on its keyboard's white
/// keys, so a group whose pitch classes are not exactly one of them (any voicing, any doubling)
/// is no chord. Real-time safe.
class CueChords {
public:
    /// A note-on at `frame` (frames in order within a period); when it begins a new frame, the
    /// previous frame's group.
    std::optional<CueGroup> note_on(std::uint32_t frame, int note) noexcept;
    /// Whether a note-on at `frame` begins a new group.
    [[nodiscard]] bool begins_group(std::uint32_t frame) const noexcept {
        return !open_ || frame != frame_;
    }
    /// Ends the period: the group in progress, if any.
    std::optional<CueGroup> finish() noexcept;

private:
    std::uint32_t frame_ = 0;
    std::uint16_t mask_ = 0;
    bool open_ = false;
};

} // namespace duet::plugins::robot
