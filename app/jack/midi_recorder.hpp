#pragma once

#include "jack/client.hpp"
#include "midi/midi_event.hpp"
#include "rt/spsc_ring.hpp"

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

namespace duet::jack {

using midi::MidiEvent;

/// A JACK client with one MIDI input, `midi_in`, that records every incoming short message with
/// its absolute frame time (the period's first frame, jack_last_frame_time, plus the event's
/// offset in the period).
///
/// The process thread pushes into a preallocated lock-free ring; one other thread drains it. A
/// full ring loses the event and counts it, the process thread never waits.
class MidiRecorder final : private ProcessHandler {
public:
    /// Opens and activates client `client_name` on `server` (empty: the default server), with
    /// room for `capacity` events between two drains. Throws JackError, or std::invalid_argument
    /// when `capacity` is 0.
    MidiRecorder(std::size_t capacity, const std::string& client_name,
                 const std::string& server = {});
    ~MidiRecorder();

    MidiRecorder(const MidiRecorder&) = delete;
    MidiRecorder& operator=(const MidiRecorder&) = delete;

    Client& client() { return client_; }
    const Client& client() const { return client_; }
    /// Full name of the input port, "client:midi_in".
    std::string port_name() const { return port_.name(); }

    /// The events recorded since the last drain, oldest first (one consumer thread only).
    std::vector<MidiEvent> drain();

    /// Events lost because the ring was full.
    std::size_t overflowed() const { return overflowed_.load(std::memory_order_acquire); }
    /// Events not recorded because they were not short messages (empty, or SysEx longer than
    /// 3 bytes).
    std::size_t rejected() const { return rejected_.load(std::memory_order_acquire); }

private:
    void process(jack_nframes_t frames) noexcept override;

    rt::SpscRing<MidiEvent> ring_;
    std::atomic<std::size_t> overflowed_{0};
    std::atomic<std::size_t> rejected_{0};

    Client client_;
    Port port_;
};

} // namespace duet::jack
