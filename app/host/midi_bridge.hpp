#pragma once

#include "host/atom_sequences.hpp"

#include <cstddef>
#include <cstdint>

#include <jack/types.h>
#include <lv2/atom/atom.h>

namespace duet::host {

/// Real-time conversions between JACK MIDI buffers and LV2 atom sequences (atom_sequences.hpp
/// for the sequences themselves). None of them allocates, locks or throws.

/// Appends to input sequence `sequence` the JACK MIDI events of `jack_buffer`, each at its frame
/// in the period. Events that do not fit are counted in `counts.dropped`.
void jack_to_sequence(void* jack_buffer, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                      const AtomUrids& urids, MidiCounts& counts) noexcept;

/// Writes the midi:MidiEvent atoms of output sequence `sequence` into `jack_buffer` (already
/// cleared for this period of `frames` frames), at their frames (clamped into the period and
/// kept in order). Anything else is counted in `counts.not_midi`, events JACK has no room for
/// in `counts.dropped`. A sequence the plugin left as a chunk or malformed writes nothing.
void sequence_to_jack(const LV2_Atom_Sequence* sequence, std::uint32_t capacity, void* jack_buffer,
                      jack_nframes_t frames, const AtomUrids& urids, MidiCounts& counts) noexcept;

} // namespace duet::host
