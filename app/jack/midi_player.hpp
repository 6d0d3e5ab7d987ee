#pragma once

#include "jack/client.hpp"
#include "midi/midi_event.hpp"
#include "rt/spsc_ring.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace duet::jack {

using midi::MidiEvent;

/// The built-in player: a JACK client with one MIDI output, `midi_out`, that plays a preloaded
/// sequence sample-accurately. Each event's frame is an offset from the start frame; in the period
/// holding start + offset, the event is written at exactly that frame.
///
/// The sequence and all playback state belong to the process thread. Other threads ask it to
/// start through a lock-free ring and read its progress from atomics.
class MidiPlayer final : private ProcessHandler {
public:
    /// Opens and activates client `client_name` on `server` (empty: the default server) with
    /// `events`, which must be sorted by frame offset, span less than 2^31 frames and hold 1 to 3
    /// bytes each. Throws std::invalid_argument naming the first bad event, or JackError.
    MidiPlayer(std::vector<MidiEvent> events, const std::string& client_name,
               const std::string& server = {});
    ~MidiPlayer();

    MidiPlayer(const MidiPlayer&) = delete;
    MidiPlayer& operator=(const MidiPlayer&) = delete;

    Client& client() { return client_; }
    /// Full name of the output port, "client:midi_out".
    std::string port_name() const { return port_.name(); }

    /// Plays the sequence from its beginning with offset 0 at absolute frame `frame` (a frame
    /// time, less than 2^31 frames ahead). Events already due when the request is taken up are
    /// written at the first frame of that period and counted as late. Restarts a running
    /// sequence. Throws JackError when the client is dead or earlier requests are not being taken.
    void start_at(jack_nframes_t frame);
    /// Plays the sequence from its beginning with offset 0 at the first frame of the period whose
    /// process callback takes the request up (the one about to run, or the next); start_frame()
    /// then tells which frame that was.
    void start_next_period();
    /// Stops the playback in the period whose process callback takes the request up: at its first
    /// frame every note the player has sounded and not yet released gets its note-off, and nothing
    /// more is played until the next start. Throws as start_at() does.
    void stop();

    /// How many start requests the process thread has taken up; each begins a playback.
    std::uint32_t playbacks() const {
        return static_cast<std::uint32_t>(published_start_.load(std::memory_order_acquire) >> 32);
    }
    /// The frame offset 0 of the latest playback fell on; nothing before the first one.
    std::optional<jack_nframes_t> start_frame() const;
    /// Events handed to the port (or dropped) so far in the latest playback.
    std::size_t events_played() const { return played_.load(std::memory_order_acquire); }
    /// Whether a playback has begun and has ended: every event of it handled, or stopped.
    bool finished() const {
        return start_frame() && (events_played() == events_.size() || stopped());
    }
    /// Whether the latest playback was stopped before its end.
    bool stopped() const { return stopped_.load(std::memory_order_acquire); }
    /// Events written later than scheduled (at the first frame of a later period), all playbacks.
    std::size_t late_events() const { return late_.load(std::memory_order_acquire); }
    /// Events the port's buffer had no room for, all playbacks.
    std::size_t dropped_events() const { return dropped_.load(std::memory_order_acquire); }

private:
    struct StartRequest {
        enum class Kind : std::uint8_t { at_frame, next_period, stop } kind;
        jack_nframes_t frame; // used for at_frame
    };

    void request(StartRequest start);
    void process(jack_nframes_t frames) noexcept override;

    const std::vector<MidiEvent> events_;
    rt::SpscRing<StartRequest> requests_{16};

    // Owned by the process thread.
    bool playing_ = false;
    jack_nframes_t start_ = 0;
    std::size_t cursor_ = 0;
    /// Notes sounding, by channel and key (note-ons written minus note-offs), to release on stop.
    std::array<std::uint8_t, 16 * 128> sounding_{};
    void track(const MidiEvent& event) noexcept;
    void release_all(void* buffer) noexcept;

    // Published by the process thread: the playback count in the high 32 bits, start_ in the low
    // ones (so a reader sees both from one playback), and counters.
    std::uint32_t playbacks_ = 0;
    std::atomic<std::uint64_t> published_start_{0};
    std::atomic<std::size_t> played_{0};
    std::atomic<std::size_t> late_{0};
    std::atomic<std::size_t> dropped_{0};
    std::atomic<bool> stopped_{false};

    Client client_;
    Port port_;
};

} // namespace duet::jack
