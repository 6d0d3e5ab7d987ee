#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <lv2/atom/atom.h>
#include <lv2/atom/util.h>
#include <lv2/urid/urid.h>

namespace duet::host {

/// The URIDs the process thread needs to build and read atom sequences.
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

/// The host's side of a port's atom sequence, whatever carries it on (JACK MIDI, an offline
/// graph's next plugin). `capacity` is the size in bytes of the whole buffer holding the
/// sequence (its atom header included). Output sequences must be 8-byte aligned; input
/// sequences need only be 4-byte aligned (InstanceOptions::atom_input_offset): events are written
/// into them byte-wise. None of these functions allocates, locks or throws.

/// An empty input sequence (nothing connected, or a paused period), ready to be appended to.
void clear_input_sequence(LV2_Atom_Sequence* sequence, const AtomUrids& urids) noexcept;

/// Appends to input sequence `sequence`, at frame 0 of the period (before any event), a
/// time:Position object saying where the host's clock is: time:frame `frame`, the clock at the
/// period's first frame, and time:speed 1 (it runs). False, and nothing written, when it does not
/// fit.
bool append_position(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                     const AtomUrids& urids) noexcept;

/// Appends one MIDI message of `size` bytes at `frame` to sequence `sequence` (events must be
/// appended in time order). False, and nothing written, when it does not fit.
bool append_midi(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                 const std::uint8_t* data, std::uint32_t size, const AtomUrids& urids) noexcept;

/// Appends `atom` (its header, then its body of atom.size bytes, contiguous) as an event at
/// `frame` to sequence `sequence` (events in time order). False, and nothing written, when it
/// does not fit.
bool append_atom(LV2_Atom_Sequence* sequence, std::uint32_t capacity, std::int64_t frame,
                 const LV2_Atom& atom) noexcept;

/// Prepares output sequence `sequence` for run(): an atom:Chunk spanning the whole capacity, as
/// the atom spec asks of hosts.
void prepare_output_sequence(LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                             const AtomUrids& urids) noexcept;

/// Whether output sequence `sequence` is a sequence the plugin wrote that lies within its
/// buffer (not a chunk it left as it was, nor malformed).
inline bool readable_sequence(const LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                              const AtomUrids& urids) noexcept {
    return sequence->atom.type == urids.sequence &&
           sequence->atom.size >= sizeof(LV2_Atom_Sequence_Body) &&
           sizeof(LV2_Atom) + std::uint64_t{sequence->atom.size} <= capacity;
}

/// Calls `take(frame, data, size)` for each midi:MidiEvent of output sequence `sequence`, in a
/// period of `frames` frames: frames clamped into the period and kept in order, as JACK MIDI and
/// an offline graph carry them on. Anything else is counted in `counts.not_midi`; empty events
/// and those `take` refuses (returns false) in `counts.dropped`. A sequence the plugin left as a
/// chunk or malformed gives nothing.
template <class Take>
void for_each_midi_out(const LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                       std::uint32_t frames, const AtomUrids& urids, MidiCounts& counts,
                       Take&& take) noexcept {
    if (!readable_sequence(sequence, capacity, urids) || frames == 0)
        return;
    std::uint32_t last = 0;
    LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
        if (event->body.type != urids.midi_event) {
            ++counts.not_midi;
            continue;
        }
        const std::int64_t frame = std::clamp<std::int64_t>(event->time.frames, 0, frames - 1);
        last = std::max(last, static_cast<std::uint32_t>(frame));
        if (event->body.size == 0 ||
            !take(last, static_cast<const std::uint8_t*>(LV2_ATOM_BODY_CONST(&event->body)),
                  event->body.size))
            ++counts.dropped;
    }
}

} // namespace duet::host
