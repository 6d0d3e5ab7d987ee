#include "host/jack_instance.hpp"

#include "host/midi_bridge.hpp"

#include <algorithm>
#include <cstring>

#include <jack/midiport.h>
#include <lv2/atom/util.h>

namespace duet::host {
namespace {

std::string client_name_for(const std::string& requested, const std::string& plugin_uri,
                            World& world) {
    std::string client = requested;
    if (client.empty()) {
        client = take_node_text(lilv_plugin_get_name(world.plugin(plugin_uri)));
        if (client.empty())
            client = plugin_uri;
    }
    const auto limit = static_cast<std::size_t>(jack_client_name_size() - 1);
    if (client.size() > limit)
        client.resize(limit);
    return client;
}

} // namespace

JackInstance::JackInstance(World& world, const std::string& uri, const InstanceOptions& options)
    : JackClientHolder(client_name_for(options.client_name, uri, world), options.server),
      Instance(world, uri, JackClientHolder::client.sample_rate(),
               JackClientHolder::client.buffer_size(), options, Pace::live),
      atom_ring_(std::size_t{1} << 18) {
    jack::Client& jack = JackClientHolder::client;
    jack_ports_.resize(ports().size());
    std::size_t largest = options.atom_capacity;
    for (const PortInfo& port : ports())
        largest = std::max<std::size_t>(largest, port.minimum_size);
    ring_scratch_.resize(sizeof(RingHeader) + largest);
    drain_scratch_.resize(ring_scratch_.size());
    try {
        for (const PortInfo& port : ports()) {
            if (port.kind == PortKind::audio || port.kind == PortKind::cv)
                jack_ports_[port.index] = port.is_input() ? jack.register_audio_input(port.symbol)
                                                          : jack.register_audio_output(port.symbol);
            else if (port.kind == PortKind::atom && port.midi)
                jack_ports_[port.index] = port.is_input() ? jack.register_midi_input(port.symbol)
                                                          : jack.register_midi_output(port.symbol);
        }
        if (jack_set_buffer_size_callback(jack.handle(), &JackInstance::on_buffer_size, this) != 0)
            throw jack::JackError("JACK client '" + jack.name() +
                                  "' cannot watch for buffer-size changes");
        jack.activate(*this);
    } catch (...) {
        jack.deactivate();
        throw;
    }
}

JackInstance::~JackInstance() {
    // The process thread stops before the instance goes.
    JackClientHolder::client.deactivate();
}

void JackInstance::process(jack_nframes_t frames) noexcept {
    const jack_nframes_t period_start = jack_last_frame_time(JackClientHolder::client.handle());
    if (clock_started_)
        clock_ += static_cast<std::int32_t>(period_start - last_period_start_);
    else
        clock_ = period_start;
    clock_started_ = true;
    last_period_start_ = period_start;
    frames_ = frames;
    Instance::process(frames, clock_, *this);
}

float* JackInstance::audio(std::uint32_t index, std::uint32_t frames) noexcept {
    const std::optional<jack::Port>& port = jack_ports_[index];
    return port ? static_cast<float*>(port->buffer(frames)) : nullptr;
}

void JackInstance::midi_in(std::uint32_t index, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                           MidiCounts& counts) noexcept {
    if (const std::optional<jack::Port>& port = jack_ports_[index])
        jack_to_sequence(port->buffer(frames_), sequence, capacity, atom_urids(), counts);
}

void JackInstance::atom_out(std::uint32_t index, const LV2_Atom_Sequence* sequence,
                            std::uint32_t capacity, std::uint32_t frames,
                            MidiCounts& counts) noexcept {
    const std::optional<jack::Port>& port = jack_ports_[index];
    if (!port) {
        // No JACK port: the events go to the owner's thread.
        if (!readable_sequence(sequence, capacity, atom_urids()))
            return;
        LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
            const std::size_t size = sizeof(RingHeader) + event->body.size;
            if (size > ring_scratch_.size()) {
                atom_dropped_.fetch_add(1, std::memory_order_relaxed);
                continue;
            }
            const RingHeader header{
                clock_ + std::clamp<std::int64_t>(event->time.frames, 0, std::int64_t{frames} - 1),
                index, event->body.type};
            std::memcpy(ring_scratch_.data(), &header, sizeof header);
            std::memcpy(ring_scratch_.data() + sizeof header, LV2_ATOM_BODY_CONST(&event->body),
                        event->body.size);
            if (!atom_ring_.push(ring_scratch_.data(), static_cast<std::uint32_t>(size)))
                atom_dropped_.fetch_add(1, std::memory_order_relaxed);
        }
        return;
    }
    void* buffer = port->buffer(frames);
    jack_midi_clear_buffer(buffer);
    sequence_to_jack(sequence, capacity, buffer, frames, atom_urids(), counts);
}

int JackInstance::on_buffer_size(jack_nframes_t frames, void* self) noexcept {
    try {
        static_cast<JackInstance*>(self)->set_block_length(frames);
    } catch (...) {
        // Periods of the new length are skipped (and counted) until a change succeeds.
    }
    return 0;
}

std::vector<PortAtomEvent> JackInstance::drain_atom_outputs() {
    std::vector<PortAtomEvent> events;
    for (;;) {
        const std::int64_t size = atom_ring_.pop(drain_scratch_.data(),
                                                 static_cast<std::uint32_t>(drain_scratch_.size()));
        if (size < 0)
            break;
        if (size < static_cast<std::int64_t>(sizeof(RingHeader)) ||
            static_cast<std::size_t>(size) > drain_scratch_.size())
            continue; // cannot happen: the process thread packs no such message
        RingHeader header{};
        std::memcpy(&header, drain_scratch_.data(), sizeof header);
        const std::uint8_t* body = drain_scratch_.data() + sizeof header;
        events.push_back({header.port,
                          {header.frame,
                           header.type,
                           {body, body + (static_cast<std::size_t>(size) - sizeof header)}}});
    }
    return events;
}

std::string JackInstance::jack_port_name(const std::string& symbol) const {
    const std::optional<jack::Port>& jack_port = jack_ports_[port(symbol).index];
    if (!jack_port)
        throw HostError("port '" + symbol + "' of '" + name() + "' has no JACK port");
    return jack_port->name();
}

} // namespace duet::host
