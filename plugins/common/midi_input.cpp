#include "common/midi_input.hpp"

#include <algorithm>
#include <cstring>

namespace duet::plugins {

namespace {
bool is_note(const std::uint8_t* bytes, std::uint32_t size) noexcept {
    const std::uint8_t type = bytes[0] & 0xF0;
    return size == 3 && (type == 0x80 || type == 0x90);
}

bool is_note_or_controller(const std::uint8_t* bytes, std::uint32_t size) noexcept {
    return is_note(bytes, size) || (size == 3 && (bytes[0] & 0xF0) == 0xB0);
}

template <class Wanted>
ReadResult read_three_byte(const LV2_Atom_Sequence* sequence, LV2_URID sequence_type,
                           LV2_URID midi_event, std::uint32_t frames,
                           std::span<midi::MidiEvent> out, Wanted wanted) noexcept {
    ReadResult result;
    const std::int64_t last_frame = frames > 0 ? std::int64_t{frames} - 1 : 0;
    for_each_event(
        sequence, sequence_type, [&](const LV2_Atom_Event& e, const std::uint8_t* bytes) {
            if (e.body.type != midi_event || e.body.size < 1 || !wanted(bytes, e.body.size))
                return;
            if (result.count < out.size()) {
                midi::MidiEvent& m = out[result.count++];
                m.frame = static_cast<std::uint32_t>(
                    std::clamp<std::int64_t>(e.time.frames, 0, last_frame));
                m.size = 3;
                std::memcpy(m.bytes.data(), bytes, 3);
            } else {
                ++result.dropped;
            }
        });
    return result;
}

} // namespace

ReadResult read_notes(const LV2_Atom_Sequence* sequence, LV2_URID sequence_type,
                      LV2_URID midi_event, std::uint32_t frames,
                      std::span<midi::MidiEvent> out) noexcept {
    return read_three_byte(sequence, sequence_type, midi_event, frames, out, is_note);
}

ReadResult read_notes_and_controllers(const LV2_Atom_Sequence* sequence, LV2_URID sequence_type,
                                      LV2_URID midi_event, std::uint32_t frames,
                                      std::span<midi::MidiEvent> out) noexcept {
    return read_three_byte(sequence, sequence_type, midi_event, frames, out, is_note_or_controller);
}

} // namespace duet::plugins
