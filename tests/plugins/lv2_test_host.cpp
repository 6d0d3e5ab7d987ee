#include "lv2_test_host.hpp"

#include "lv2_path.hpp"
#include "support/allocation/allocation_counter.hpp"

#include <array>
#include <stdexcept>
#include <thread>

#include <lv2/atom/forge.h>
#include <lv2/midi/midi.h>
#include <lv2/time/time.h>

namespace duet::test {

Lv2TestHost::Lv2TestHost(const std::string& plugin_uri, const Options& options)
    : uri_(plugin_uri), world_(lv2_path(options.lv2_path)) {
    host::InstanceOptions instance_options;
    instance_options.atom_capacity = options.atom_capacity;
    instance_options.atom_input_offset = options.input_offset;
    instance_options.worker_queue = options.worker_queue;
    instance_options.log_sink = [this](std::string_view, std::string_view, std::string_view text) {
        const std::lock_guard lock(log_mutex_);
        log_messages_.emplace_back(text);
    };
    instance_ =
        std::make_unique<host::Instance>(world_, uri_, options.sample_rate, options.block_length,
                                         instance_options, host::Pace::live);
    io_ = std::make_unique<QueuedPortIo>(*instance_, options.atom_capacity);
}

Lv2TestHost::~Lv2TestHost() = default;

std::vector<std::string> Lv2TestHost::log_messages() const {
    const std::lock_guard lock(log_mutex_);
    return log_messages_;
}

std::string Lv2TestHost::save_state(const std::string& uri) const {
    return instance_->save_state(uri);
}

void Lv2TestHost::restore_state(const std::string& turtle, bool ports) {
    if (ports)
        instance_->restore_state(turtle);
    else
        instance_->restore_properties(turtle);
}

Lv2TestHost::Control Lv2TestHost::control(const std::string& symbol) {
    const host::PortInfo& port = instance_->port(symbol);
    if (port.kind != host::PortKind::control)
        throw std::invalid_argument("Lv2TestHost: port '" + symbol + "' is not a control port");
    return Control(*instance_, port.index);
}

void Lv2TestHost::set_output_capacity(const std::string& symbol, std::uint32_t bytes) {
    const host::PortInfo& port = instance_->port(symbol);
    if (port.kind != host::PortKind::atom || !port.is_output())
        throw std::invalid_argument("Lv2TestHost: '" + symbol + "' is not an atom output");
    io_->set_output_capacity(port.index, bytes);
}

void Lv2TestHost::queue_midi(const std::string& symbol, std::uint64_t frame,
                             std::span<const std::uint8_t> bytes) {
    if (bytes.empty() || bytes.size() > 3)
        throw std::invalid_argument("Lv2TestHost: bad MIDI message for '" + symbol + "'");
    queue_atom(symbol, frame, map(LV2_MIDI__MidiEvent), bytes);
}

void Lv2TestHost::queue_atom(const std::string& symbol, std::uint64_t frame, LV2_URID type,
                             std::span<const std::uint8_t> body) {
    const host::PortInfo& port = instance_->port(symbol);
    if (port.kind != host::PortKind::atom || !port.is_input() || frame < clock_)
        throw std::invalid_argument("Lv2TestHost: cannot queue an atom for '" + symbol + "'");
    io_->queue(port.index, frame, type, std::vector<std::uint8_t>(body.begin(), body.end()));
}

void Lv2TestHost::queue_position(const std::string& symbol, std::uint64_t frame) {
    std::array<std::uint64_t, 16> buffer{};
    LV2_Atom_Forge forge;
    lv2_atom_forge_init(&forge, map_feature());
    lv2_atom_forge_set_buffer(&forge, reinterpret_cast<std::uint8_t*>(buffer.data()),
                              sizeof buffer);
    LV2_Atom_Forge_Frame object;
    lv2_atom_forge_object(&forge, &object, 0, map(LV2_TIME__Position));
    lv2_atom_forge_key(&forge, map(LV2_TIME__frame));
    lv2_atom_forge_long(&forge, static_cast<std::int64_t>(frame));
    lv2_atom_forge_key(&forge, map(LV2_TIME__speed));
    lv2_atom_forge_float(&forge, 1.0f);
    lv2_atom_forge_pop(&forge, &object);
    const auto* atom = reinterpret_cast<const LV2_Atom*>(buffer.data());
    const auto* body = reinterpret_cast<const std::uint8_t*>(atom + 1);
    queue_atom(symbol, frame, atom->type, std::span(body, atom->size));
}

void Lv2TestHost::run(std::uint64_t frames) {
    const std::uint32_t period = instance_->block_length();
    for (std::uint64_t done = 0; done < frames; done += period) {
        io_->begin_period(clock_, period);
        std::size_t counted = 0;
        {
            const CountAllocations audio_thread(CountAllocations::Threads::this_thread);
            instance_->process(period, static_cast<std::int64_t>(clock_ - unannounced_), *io_);
            counted = audio_thread.count();
        }
        allocations_ += counted;
        clock_ += period;
        io_->end_period();
    }
}

std::vector<OutputAtom> Lv2TestHost::take_output(const std::string& symbol) {
    return io_->take(index(symbol));
}

bool Lv2TestHost::wait_for_work(std::size_t count, std::chrono::milliseconds timeout) const {
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    while (instance_->work_done() < count) {
        if (std::chrono::steady_clock::now() > give_up)
            return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
}

} // namespace duet::test
