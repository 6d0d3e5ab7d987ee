#include "host/midi_bridge.hpp"

#include <jack/midiport.h>

namespace duet::host {

void jack_to_sequence(void* jack_buffer, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                      const AtomUrids& urids, MidiCounts& counts) noexcept {
    if (jack_buffer == nullptr)
        return;
    const jack_nframes_t count = jack_midi_get_event_count(jack_buffer);
    for (jack_nframes_t i = 0; i < count; ++i) {
        jack_midi_event_t event{};
        if (jack_midi_event_get(&event, jack_buffer, i) != 0 || event.size == 0)
            continue;
        if (!append_midi(sequence, capacity, event.time, event.buffer,
                         static_cast<std::uint32_t>(event.size), urids))
            ++counts.dropped;
    }
}

void sequence_to_jack(const LV2_Atom_Sequence* sequence, std::uint32_t capacity, void* jack_buffer,
                      jack_nframes_t frames, const AtomUrids& urids, MidiCounts& counts) noexcept {
    for_each_midi_out(
        sequence, capacity, frames, urids, counts,
        [jack_buffer](std::uint32_t frame, const std::uint8_t* data, std::uint32_t size) {
            return jack_midi_event_write(jack_buffer, frame, data, size) == 0;
        });
}

} // namespace duet::host
