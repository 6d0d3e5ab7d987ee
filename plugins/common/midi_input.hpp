#pragma once

#include "midi/midi_event.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include <lv2/atom/atom.h>
#include <lv2/urid/urid.h>

namespace duet::plugins {

/// Calls `visit(header, body)` for each event of an atom:Sequence of `sequence_type`, in order:
/// the event's header copied out (frames, body size and type) and a pointer to its body bytes.
/// A null port, an atom that is not such a sequence or a truncated event ends the input. Reads
/// the buffer byte-wise, so the sequence need only be 4-byte aligned (jalv 1.6.6 hands plugins
/// sequences at addresses 4 modulo 8); a body must be copied before it is read as a struct.
template <class Visit>
void for_each_event(const LV2_Atom_Sequence* sequence, LV2_URID sequence_type,
                    Visit visit) noexcept {
    if (sequence == nullptr)
        return;
    LV2_Atom header{};
    std::memcpy(&header, sequence, sizeof header);
    if (header.type != sequence_type || header.size < sizeof(LV2_Atom_Sequence_Body))
        return;
    const auto* body = reinterpret_cast<const std::uint8_t*>(sequence) + sizeof(LV2_Atom);
    const std::uint8_t* end = body + header.size;
    for (const std::uint8_t* event = body + sizeof(LV2_Atom_Sequence_Body);
         static_cast<std::size_t>(end - event) >= sizeof(LV2_Atom_Event);) {
        LV2_Atom_Event e{};
        std::memcpy(&e, event, sizeof e);
        const std::uint8_t* bytes = event + sizeof(LV2_Atom_Event);
        const auto room = static_cast<std::size_t>(end - bytes);
        if (e.body.size > room)
            break; // a truncated event ends the sequence
        visit(static_cast<const LV2_Atom_Event&>(e), bytes);
        const std::size_t step = (std::size_t{e.body.size} + 7u) & ~std::size_t{7}; // padded
        if (step >= room)
            break;
        event = bytes + step;
    }
}

/// What read_notes() found in one cycle's input.
struct ReadResult {
    std::size_t count = 0;   ///< note messages copied
    std::size_t dropped = 0; ///< note messages beyond the output's room
};

/// Copies the note-on and note-off messages (status 0x8n or 0x9n, three bytes, any channel) of
/// one cycle's MIDI input, an atom:Sequence of `sequence_type` stamped in frames, into `out` in
/// their order, each frame clamped into the period [0, frames). Every other event is skipped; a
/// null port, an atom that is not a sequence or a truncated event ends the input. Real-time safe;
/// reads the buffer in place and byte-wise, so the sequence need only be 4-byte aligned (jalv
/// 1.6.6 hands plugins sequences at addresses 4 modulo 8).
ReadResult read_notes(const LV2_Atom_Sequence* sequence, LV2_URID sequence_type,
                      LV2_URID midi_event, std::uint32_t frames,
                      std::span<midi::MidiEvent> out) noexcept;

/// As read_notes, with the control changes (status 0xBn) too: a cue stream's lead
/// (midi::cue_lead) travels in controllers.
ReadResult read_notes_and_controllers(const LV2_Atom_Sequence* sequence, LV2_URID sequence_type,
                                      LV2_URID midi_event, std::uint32_t frames,
                                      std::span<midi::MidiEvent> out) noexcept;

} // namespace duet::plugins
