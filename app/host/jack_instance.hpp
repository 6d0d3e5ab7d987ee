#pragma once

#include "host/atom_event.hpp"
#include "host/byte_ring.hpp"
#include "host/instance.hpp"
#include "jack/client.hpp"

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace duet::host {

namespace detail {
/// Opens the JACK client before the Instance that runs at its rate is made (a base initialised
/// first).
struct JackClientHolder {
    JackClientHolder(const std::string& name, const std::string& server) : client(name, server) {}
    jack::Client client;
};
} // namespace detail

/// The JACK backend: one Instance run as its own JACK client, as jalv runs one.
///
/// The JACK client is named after the plugin's doap:name ("Duet Accompanist"); each audio and CV
/// port becomes a JACK audio port and each atom port that supports midi:MidiEvent a JACK MIDI
/// port, named after the port's symbol ("Duet Accompanist:melody_in"). Control ports have no JACK
/// port: set_control() and control() reach them. Other atom inputs get an empty sequence; what
/// the plugin writes on other atom outputs (the meter's notify) goes over a lock-free ring to the
/// owner's thread, as jalv sends it to its UI: drain_atom_outputs().
///
/// The process callback runs the instance once per period at JACK's buffer size, with JACK's
/// frame time (counted in 64 bits) as the host's clock, and converts JACK MIDI into atom
/// sequences with the events' frames and back (dropping and counting what does not fit). JACK's
/// buffer-size callback changes the instance's block length (Instance::set_block_length).
class JackInstance final : private detail::JackClientHolder,
                           public Instance,
                           private PortIo,
                           private jack::ProcessHandler {
public:
    /// Opens the JACK client (options.server, options.client_name), instantiates plugin `uri`
    /// at JACK's sample rate and block length with its ports, and activates it. Throws as
    /// Instance does, or jack::JackError (naming the client and server: no server, a port that
    /// cannot be registered); on any of them, nothing is left behind (no JACK client, no
    /// instance).
    JackInstance(World& world, const std::string& uri, const InstanceOptions& options = {});
    ~JackInstance() override;

    jack::Client& client() { return JackClientHolder::client; }
    /// The name JACK gave the client.
    const std::string& client_name() const { return JackClientHolder::client.name(); }
    /// The full JACK name of the port of symbol `symbol` ("Duet Accompanist:melody_in"); throws
    /// HostError when that port has no JACK port (a control port, or a non-MIDI atom port).
    std::string jack_port_name(const std::string& symbol) const;

    /// The events the plugin wrote on its atom outputs that have no JACK port, since the last
    /// call, in order, stamped on the host's clock (JACK's frame time in 64 bits). Owner's
    /// thread; one caller.
    std::vector<PortAtomEvent> drain_atom_outputs();
    /// Events lost because the ring was full (the owner did not drain it in time) or an event
    /// was larger than the ring.
    std::size_t atom_outputs_dropped() const {
        return atom_dropped_.load(std::memory_order_relaxed);
    }

private:
    /// An event's header in the ring, followed by its body.
    struct RingHeader {
        std::int64_t frame;
        std::uint32_t port;
        std::uint32_t type;
    };

    void process(jack_nframes_t frames) noexcept override;
    float* audio(std::uint32_t index, std::uint32_t frames) noexcept override;
    void midi_in(std::uint32_t index, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                 MidiCounts& counts) noexcept override;
    void atom_out(std::uint32_t index, const LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                  std::uint32_t frames, MidiCounts& counts) noexcept override;
    static int on_buffer_size(jack_nframes_t frames, void* self) noexcept;

    std::vector<std::optional<jack::Port>> jack_ports_; ///< by port index
    ByteRing atom_ring_;                                ///< non-MIDI atom outputs, to the owner
    std::vector<std::uint8_t> ring_scratch_;            ///< process thread: one event, packed
    std::vector<std::uint8_t> drain_scratch_;           ///< owner's thread
    std::atomic<std::size_t> atom_dropped_{0};
    jack_nframes_t frames_ = 0; ///< the period's, process thread
    /// The process thread's: the host's clock, JACK's frame time counted in 64 bits.
    bool clock_started_ = false;
    std::int64_t clock_ = 0;
    jack_nframes_t last_period_start_ = 0;
};

} // namespace duet::host
