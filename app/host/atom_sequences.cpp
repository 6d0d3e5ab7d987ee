#include "host/atom_sequences.hpp"

#include <cstring>

namespace duet::host {

void clear_input_sequence(LV2_Atom_Sequence* sequence, const AtomUrids& urids) noexcept {
    sequence->atom.size = sizeof(LV2_Atom_Sequence_Body);
    sequence->atom.type = urids.sequence;
    sequence->body.unit = 0;
    sequence->body.pad = 0;
}

bool append_position(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                     const AtomUrids& urids) noexcept {
    // The event: its frame, then an atom:Object of two properties (a Long and a Float, padded).
    struct Position {
        LV2_Atom_Event event;
        LV2_Atom_Object_Body object;
        LV2_Atom_Property_Body frame_key;
        std::int64_t frame;
        LV2_Atom_Property_Body speed_key;
        float speed;
        float padding;
    };
    static_assert(sizeof(Position) == 72);
    const std::uint64_t used = sizeof(LV2_Atom) + std::uint64_t{sequence->atom.size};
    if (used + sizeof(Position) > capacity)
        return false;
    Position position{};
    position.event.time.frames = 0;
    position.event.body.type = urids.object;
    // The object's size counts its last property's padding, as LV2's forge writes it.
    position.event.body.size =
        static_cast<std::uint32_t>(sizeof(Position) - sizeof(LV2_Atom_Event));
    position.object.id = 0;
    position.object.otype = urids.time_position;
    position.frame_key.key = urids.time_frame;
    position.frame_key.value = {sizeof(std::int64_t), urids.long_number};
    position.frame = frame;
    position.speed_key.key = urids.time_speed;
    position.speed_key.value = {sizeof(float), urids.float_number};
    position.speed = 1.0f;
    std::memcpy(reinterpret_cast<std::uint8_t*>(sequence) + used, &position, sizeof position);
    sequence->atom.size += static_cast<std::uint32_t>(sizeof position);
    return true;
}

void prepare_output_sequence(LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                             const AtomUrids& urids) noexcept {
    sequence->atom.size = capacity - static_cast<std::uint32_t>(sizeof(LV2_Atom));
    sequence->atom.type = urids.chunk;
}

bool append_midi(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                 const std::uint8_t* data, std::uint32_t size, const AtomUrids& urids) noexcept {
    const std::uint64_t used = sizeof(LV2_Atom) + std::uint64_t{sequence->atom.size};
    const std::uint64_t needed =
        lv2_atom_pad_size(static_cast<std::uint32_t>(sizeof(LV2_Atom_Event) + size));
    if (used + needed > capacity)
        return false;
    // Written byte-wise: an input sequence may be only 4-byte aligned.
    LV2_Atom_Event header{};
    header.time.frames = frame;
    header.body.size = size;
    header.body.type = urids.midi_event;
    auto* out = reinterpret_cast<std::uint8_t*>(sequence) + used;
    std::memcpy(out, &header, sizeof header);
    std::memcpy(out + sizeof header, data, size);
    sequence->atom.size += static_cast<std::uint32_t>(needed);
    return true;
}

bool append_atom(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                 const LV2_Atom& atom) noexcept {
    const std::uint64_t used = sizeof(LV2_Atom) + std::uint64_t{sequence->atom.size};
    const std::uint64_t needed = lv2_atom_pad_size(
        static_cast<std::uint32_t>(sizeof(LV2_Atom_Event::time) + sizeof(LV2_Atom) + atom.size));
    if (used + needed > capacity)
        return false;
    // Written byte-wise: an input sequence may be only 4-byte aligned.
    auto* out = reinterpret_cast<std::uint8_t*>(sequence) + used;
    std::memcpy(out, &frame, sizeof(LV2_Atom_Event::time));
    std::memcpy(out + sizeof(LV2_Atom_Event::time), &atom, sizeof(LV2_Atom) + atom.size);
    sequence->atom.size += static_cast<std::uint32_t>(needed);
    return true;
}

} // namespace duet::host
