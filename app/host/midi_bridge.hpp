#pragma once

#include <cstddef>
#include <cstdint>

#include <jack/types.h>
#include <lv2/atom/atom.h>
#include <lv2/urid/urid.h>

namespace duet::host {

/// The URIDs the audio thread needs to build and read atom sequences.
struct AtomUrids {
    LV2_URID sequence = 0;
    LV2_URID chunk = 0;
    LV2_URID midi_event = 0;
    LV2_URID object = 0;        ///< atom:Object
    LV2_URID long_number = 0;   ///< atom:Long
    LV2_URID float_number = 0;  ///< atom:Float
    LV2_URID time_position = 0; ///< time:Position
    LV2_URID time_frame = 0;    ///< time:frame
    LV2_URID time_speed = 0;    ///< time:speed
};

/// What one period's MIDI conversion could not carry.
struct MidiCounts {
    std::size_t dropped = 0;  ///< events that did not fit into the destination buffer
    std::size_t not_midi = 0; ///< atoms of an output sequence that are not midi:MidiEvent
};

/// Real-time conversions between JACK MIDI buffers and LV2 atom sequences. `capacity` is the
/// size in bytes of the whole buffer holding the sequence (its atom header included); sequences
/// must be 8-byte aligned. None of them allocates, locks or throws.

/// An empty input sequence (no JACK port behind it, or a paused period), ready to be appended to.
void clear_input_sequence(LV2_Atom_Sequence* sequence, const AtomUrids& urids) noexcept;

/// Appends to input sequence `sequence`, at frame 0 of the period (before any event), a
/// time:Position object saying where the host's clock is: time:frame `frame`, the clock at the
/// period's first frame, and time:speed 1 (it runs). False, and nothing written, when it does not
/// fit.
bool append_position(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                     const AtomUrids& urids) noexcept;

/// Appends to input sequence `sequence` the JACK MIDI events of `jack_buffer`, each at its frame
/// in the period. Events that do not fit are counted in `counts.dropped`.
void jack_to_sequence(void* jack_buffer, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                      const AtomUrids& urids, MidiCounts& counts) noexcept;

/// Prepares output sequence `sequence` for run(): an atom:Chunk spanning the whole capacity, as
/// the atom spec asks of hosts.
void prepare_output_sequence(LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                             const AtomUrids& urids) noexcept;

/// Writes the midi:MidiEvent atoms of output sequence `sequence` into `jack_buffer` (already
/// cleared for this period of `frames` frames), at their frames (clamped into the period and
/// kept in order). Anything else is counted in `counts.not_midi`, events JACK has no room for
/// in `counts.dropped`. A sequence the plugin left as a chunk or malformed writes nothing.
void sequence_to_jack(const LV2_Atom_Sequence* sequence, std::uint32_t capacity, void* jack_buffer,
                      jack_nframes_t frames, const AtomUrids& urids, MidiCounts& counts) noexcept;

} // namespace duet::host
