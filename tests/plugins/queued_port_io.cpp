#include "queued_port_io.hpp"

#include "host/atom_sequences.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include <lv2/atom/util.h>

namespace duet::test {

QueuedPortIo::QueuedPortIo(const host::Instance& instance, std::uint32_t atom_capacity)
    : urids_(instance.atom_urids()), outputs_(instance.ports().size()) {
    for (const host::PortInfo& port : instance.ports()) {
        if (port.kind == host::PortKind::audio || port.kind == host::PortKind::cv)
            throw std::invalid_argument("the test host gives no audio or CV buffers: port '" +
                                        port.symbol + "'");
        if (port.kind == host::PortKind::atom && port.is_output()) {
            // As large as the instance's buffer (InstanceOptions::atom_capacity, rsz:minimumSize).
            const std::uint32_t bytes = std::max({port.minimum_size, atom_capacity, 64u});
            outputs_[port.index].copy.assign(bytes / 8 + 2, 0);
        }
    }
}

void QueuedPortIo::queue(std::uint32_t port, std::uint64_t frame, LV2_URID type,
                         std::vector<std::uint8_t> body) {
    const auto later =
        std::upper_bound(queued_.begin(), queued_.end(), frame,
                         [](std::uint64_t f, const Queued& queued) { return f < queued.frame; });
    // The atom, header and body, in 8-byte words.
    std::vector<std::uint64_t> atom((sizeof(LV2_Atom) + body.size() + 7) / 8);
    const LV2_Atom header{static_cast<std::uint32_t>(body.size()), type};
    std::memcpy(atom.data(), &header, sizeof header);
    std::memcpy(reinterpret_cast<std::uint8_t*>(atom.data()) + sizeof header, body.data(),
                body.size());
    queued_.insert(later, Queued{frame, port, std::move(atom)});
}

void QueuedPortIo::set_output_capacity(std::uint32_t port, std::uint32_t bytes) {
    outputs_.at(port).capacity = bytes;
}

void QueuedPortIo::begin_period(std::uint64_t clock, std::uint32_t frames) {
    clock_ = clock;
    due_ = 0;
    while (due_ < queued_.size() && queued_[due_].frame < clock + frames)
        ++due_;
    for (Output& output : outputs_)
        output.written = false;
}

void QueuedPortIo::end_period() {
    queued_.erase(queued_.begin(), queued_.begin() + static_cast<std::ptrdiff_t>(due_));
    due_ = 0;
    for (Output& output : outputs_) {
        if (!output.written)
            continue;
        const auto* sequence = reinterpret_cast<const LV2_Atom_Sequence*>(output.copy.data());
        LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
            const auto* begin = reinterpret_cast<const std::uint8_t*>(&event->body);
            output.collected.push_back(
                {clock_ + static_cast<std::uint64_t>(event->time.frames),
                 std::vector<std::uint8_t>(begin, begin + sizeof(LV2_Atom) + event->body.size)});
        }
    }
    if (overflowed_) {
        overflowed_ = false;
        throw std::runtime_error("the test host's atoms found no room in a period from frame " +
                                 std::to_string(clock_));
    }
}

std::vector<OutputAtom> QueuedPortIo::take(std::uint32_t port) {
    std::vector<OutputAtom> taken;
    taken.swap(outputs_.at(port).collected);
    return taken;
}

float* QueuedPortIo::audio(std::uint32_t, std::uint32_t) noexcept {
    return nullptr;
}

void QueuedPortIo::midi_in(std::uint32_t index, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                           host::MidiCounts& counts) noexcept {
    for (std::size_t i = 0; i < due_; ++i) {
        const Queued& atom = queued_[i];
        if (atom.port != index)
            continue;
        const std::int64_t frame =
            atom.frame < clock_ ? 0 : static_cast<std::int64_t>(atom.frame - clock_);
        if (!host::append_atom(sequence, capacity, frame,
                               *reinterpret_cast<const LV2_Atom*>(atom.atom.data()))) {
            ++counts.dropped;
            overflowed_ = true;
        }
    }
}

void QueuedPortIo::atom_out(std::uint32_t index, const LV2_Atom_Sequence* sequence,
                            std::uint32_t capacity, std::uint32_t, host::MidiCounts&) noexcept {
    Output& output = outputs_[index];
    if (!host::readable_sequence(sequence, capacity, urids_))
        return;
    const std::size_t size = sizeof(LV2_Atom) + std::size_t{sequence->atom.size};
    if (size > output.copy.size() * sizeof(std::uint64_t)) {
        overflowed_ = true;
        return;
    }
    std::memcpy(output.copy.data(), sequence, size);
    output.written = true;
}

std::uint32_t QueuedPortIo::atom_out_capacity(std::uint32_t index,
                                              std::uint32_t capacity) noexcept {
    return std::min(capacity, outputs_[index].capacity);
}

} // namespace duet::test
