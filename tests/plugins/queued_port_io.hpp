#pragma once

#include "host/instance.hpp"

#include <cstdint>
#include <vector>

#include <lv2/atom/atom.h>
#include <lv2/urid/urid.h>

namespace duet::test {

/// One atom an output port wrote: its frame on the host's clock and the atom, header first.
struct OutputAtom {
    std::uint64_t frame = 0;
    std::vector<std::uint8_t> bytes;
    const LV2_Atom& atom() const { return *reinterpret_cast<const LV2_Atom*>(bytes.data()); }
};

/// The test host's backend (host::PortIo) for one instance: the atoms a test queued go into the
/// input sequences at their frames, and what the atom outputs write is copied out. Inside
/// Instance::process nothing allocates (the copies go into buffers made beforehand), so the
/// allocations counted around process() are the plugin's own. Audio and CV ports get no buffer:
/// the plugins under test have none.
class QueuedPortIo final : public host::PortIo {
public:
    /// Buffers for the atom outputs of `instance`, as large as its InstanceOptions give them.
    QueuedPortIo(const host::Instance& instance, std::uint32_t atom_capacity);

    /// An atom (`type`, `body`) for atom input `port` at `frame` on the host's clock, after those
    /// queued before at that frame.
    void queue(std::uint32_t port, std::uint64_t frame, LV2_URID type,
               std::vector<std::uint8_t> body);
    /// From the next period on, output `port` may fill `bytes` (its buffer's size at most).
    void set_output_capacity(std::uint32_t port, std::uint32_t bytes);

    /// Around Instance::process of the period of `frames` frames from `clock` (the host's): the
    /// atoms due in it are those queued before its end (those of frames already gone come at its
    /// first frame, late). end_period() keeps what the outputs wrote and drops the atoms
    /// delivered; it throws std::runtime_error when an input sequence or a copy had no room.
    void begin_period(std::uint64_t clock, std::uint32_t frames);
    void end_period();

    /// The atoms output `port` has written since the last call.
    std::vector<OutputAtom> take(std::uint32_t port);

    float* audio(std::uint32_t index, std::uint32_t frames) noexcept override;
    void midi_in(std::uint32_t index, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                 host::MidiCounts& counts) noexcept override;
    void atom_out(std::uint32_t index, const LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                  std::uint32_t frames, host::MidiCounts& counts) noexcept override;
    std::uint32_t atom_out_capacity(std::uint32_t index, std::uint32_t capacity) noexcept override;

private:
    struct Queued {
        std::uint64_t frame = 0;
        std::uint32_t port = 0;
        std::vector<std::uint64_t> atom; ///< header, then body
    };
    struct Output {
        std::vector<std::uint64_t> copy; ///< the sequence of the latest period (8-byte aligned)
        bool written = false;            ///< copy holds a sequence the plugin wrote
        std::uint32_t capacity = UINT32_MAX;
        std::vector<OutputAtom> collected;
    };

    const host::AtomUrids& urids_;
    std::vector<Queued> queued_;  ///< by frame
    std::vector<Output> outputs_; ///< by port index (empty for other ports)
    std::uint64_t clock_ = 0;
    std::size_t due_ = 0; ///< queued_[0, due_) go into this period
    bool overflowed_ = false;
};

} // namespace duet::test
