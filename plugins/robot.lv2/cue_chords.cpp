#include "cue_chords.hpp"

namespace duet::plugins::robot {

std::optional<music::Chord> triad_of(std::uint16_t mask) noexcept {
    return music::chord_from_pitch_class_mask(mask);
}

std::optional<CueGroup> CueChords::note_on(std::uint32_t frame, int note) noexcept {
    std::optional<CueGroup> closed;
    if (open_ && frame != frame_)
        closed = finish();
    if (!open_) {
        open_ = true;
        frame_ = frame;
        mask_ = 0;
    }
    mask_ = static_cast<std::uint16_t>(mask_ | (1u << (((note % 12) + 12) % 12)));
    return closed;
}

std::optional<CueGroup> CueChords::finish() noexcept {
    if (!open_)
        return std::nullopt;
    open_ = false;
    return CueGroup{frame_, triad_of(mask_)};
}

} // namespace duet::plugins::robot
