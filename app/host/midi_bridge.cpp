#include "host/midi_bridge.hpp"

#include <algorithm>
#include <cstring>

#include <jack/midiport.h>
#include <lv2/atom/util.h>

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

void jack_to_sequence(void* jack_buffer, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                      const AtomUrids& urids, MidiCounts& counts) noexcept {
    if (jack_buffer == nullptr)
        return;
    const jack_nframes_t count = jack_midi_get_event_count(jack_buffer);
    auto* bytes = reinterpret_cast<std::uint8_t*>(sequence);
    for (jack_nframes_t i = 0; i < count; ++i) {
        jack_midi_event_t event{};
        if (jack_midi_event_get(&event, jack_buffer, i) != 0 || event.size == 0)
            continue;
        const std::uint64_t used = sizeof(LV2_Atom) + std::uint64_t{sequence->atom.size};
        const std::uint64_t needed =
            lv2_atom_pad_size(static_cast<std::uint32_t>(sizeof(LV2_Atom_Event) + event.size));
        if (used + needed > capacity) {
            ++counts.dropped;
            continue;
        }
        auto* out = reinterpret_cast<LV2_Atom_Event*>(bytes + used);
        out->time.frames = event.time;
        out->body.type = urids.midi_event;
        out->body.size = static_cast<std::uint32_t>(event.size);
        std::memcpy(out + 1, event.buffer, event.size);
        sequence->atom.size += static_cast<std::uint32_t>(needed);
    }
}

void prepare_output_sequence(LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                             const AtomUrids& urids) noexcept {
    sequence->atom.size = capacity - static_cast<std::uint32_t>(sizeof(LV2_Atom));
    sequence->atom.type = urids.chunk;
}

void sequence_to_jack(const LV2_Atom_Sequence* sequence, std::uint32_t capacity, void* jack_buffer,
                      jack_nframes_t frames, const AtomUrids& urids, MidiCounts& counts) noexcept {
    if (sequence->atom.type != urids.sequence ||
        sequence->atom.size < sizeof(LV2_Atom_Sequence_Body) ||
        sizeof(LV2_Atom) + std::uint64_t{sequence->atom.size} > capacity || frames == 0)
        return;
    jack_nframes_t last = 0;
    LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
        if (event->body.type != urids.midi_event) {
            ++counts.not_midi;
            continue;
        }
        const std::int64_t frame = std::clamp<std::int64_t>(event->time.frames, 0, frames - 1);
        last = std::max(last, static_cast<jack_nframes_t>(frame));
        if (event->body.size == 0 || jack_midi_event_write(jack_buffer, last,
                                                           static_cast<const jack_midi_data_t*>(
                                                               LV2_ATOM_BODY_CONST(&event->body)),
                                                           event->body.size) != 0)
            ++counts.dropped;
    }
}

} // namespace duet::host
