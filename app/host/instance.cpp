#include "host/instance.hpp"

#include "host/host_error.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include <lv2/atom/atom.h>
#include <lv2/buf-size/buf-size.h>
#include <lv2/midi/midi.h>
#include <lv2/options/options.h>
#include <lv2/time/time.h>
#include <lv2/worker/worker.h>

namespace duet::host {
namespace {

std::string plugin_name(const LilvPlugin* plugin) {
    std::string name = take_node_text(lilv_plugin_get_name(plugin));
    return name.empty() ? node_text(lilv_plugin_get_uri(plugin)) : name;
}

// The plugin, once it is known that this host can run it.
const LilvPlugin* runnable(const World& world, const std::string& uri) {
    const LilvPlugin* plugin = world.plugin(uri);
    HostFeatures::require_all(world.lilv(), plugin, plugin_name(plugin));
    return plugin;
}

std::uint32_t rounded_to_8(std::uint32_t bytes) {
    return (bytes + 7u) & ~7u;
}

} // namespace

Instance::Pause::Pause(Instance& instance) : instance_(instance) {
    instance_.pause_requests_.fetch_add(1, std::memory_order_seq_cst);
    // The audio thread marks itself in the callback before it looks at the pause requests, so
    // once it is seen out of the callback, later callbacks see the request and skip the plugin.
    while (instance_.in_process_.load(std::memory_order_seq_cst))
        std::this_thread::sleep_for(std::chrono::microseconds(200));
}

Instance::Pause::~Pause() {
    instance_.pause_requests_.fetch_sub(1, std::memory_order_seq_cst);
}

Instance::Instance(World& world, const std::string& uri, double sample_rate,
                   std::uint32_t block_length, const InstanceOptions& options, Pace pace)
    : world_(world), plugin_(runnable(world, uri)), uri_(uri), name_(plugin_name(plugin_)),
      options_(options), sample_rate_(sample_rate), pace_(pace),
      ports_(describe_ports(world, plugin_)),
      thread_safe_restore_(
          lilv_plugin_has_feature(plugin_, world.nodes().state_thread_safe_restore)),
      log_(name_, world.urids(), options_.log_sink), worker_(options_.worker_queue),
      controls_(std::max<std::size_t>(options_.control_queue, 1)) {
    UridMap& urids = world_.urids();
    atom_urids_ = {
        urids.map(LV2_ATOM__Sequence), urids.map(LV2_ATOM__Chunk), urids.map(LV2_MIDI__MidiEvent),
        urids.map(LV2_ATOM__Object),   urids.map(LV2_ATOM__Long),  urids.map(LV2_ATOM__Float),
        urids.map(LV2_TIME__Position), urids.map(LV2_TIME__frame), urids.map(LV2_TIME__speed)};
    atom_float_ = urids.map(LV2_ATOM__Float);
    parameters_ = describe_parameters(world_, plugin_);
    for (const PortInfo& port : ports_)
        if (port.patch_messages && !patch_port_)
            patch_port_ = port.index;
    patch_message_ = std::make_unique<std::uint64_t[]>(kPatchMessageBytes / 8);

    if (options_.atom_input_offset != 0 && options_.atom_input_offset != 4)
        throw HostError("LV2 plugin '" + name_ + "' <" + uri_ + ">: atom inputs can begin 0 or 4 " +
                        "bytes into their buffers, not " +
                        std::to_string(options_.atom_input_offset));
    const std::size_t count = ports_.size();
    control_values_.assign(count, 0.0f);
    published_ = std::make_unique<std::atomic<float>[]>(count);
    saved_values_.assign(count, 0.0f);
    atom_buffers_.resize(count);
    atom_capacity_.assign(count, 0);
    std::uint32_t sequence_size = rounded_to_8(std::max<std::uint32_t>(options_.atom_capacity, 64));
    for (const PortInfo& port : ports_) {
        if (port.kind == PortKind::other && !port.connection_optional)
            throw HostError("LV2 plugin '" + name_ + "' <" + uri_ + ">: port '" + port.symbol +
                            "' is of a kind this host cannot connect");
        if (port.kind == PortKind::control) {
            const float value =
                port.free_wheeling ? (pace_ == Pace::free_wheel ? 1.0f : 0.0f) : port.default_value;
            control_values_[port.index] = value;
            published_[port.index].store(value, std::memory_order_relaxed);
        }
        if (port.kind == PortKind::atom) {
            const std::uint32_t capacity = rounded_to_8(
                std::max({port.minimum_size, options_.atom_capacity, std::uint32_t{64}}));
            atom_capacity_[port.index] = capacity;
            atom_buffers_[port.index] = std::make_unique<std::uint64_t[]>(capacity / 8 + 1);
            sequence_size = std::max(sequence_size, capacity);
        }
    }

    const std::uint32_t block = block_length;
    BlockOptions block_options;
    block_options.sample_rate = static_cast<float>(sample_rate);
    block_options.block_length = static_cast<std::int32_t>(block);
    block_options.sequence_size = static_cast<std::int32_t>(sequence_size);
    features_ = std::make_unique<HostFeatures>(urids, log_, worker_, block_options);
    if (!features_->offers(LV2_BUF_SIZE__powerOf2BlockLength)) {
        LilvNode* power_of_two = lilv_new_uri(world_.lilv(), LV2_BUF_SIZE__powerOf2BlockLength);
        LilvNodes* required = lilv_plugin_get_required_features(plugin_);
        const bool needed = lilv_nodes_contains(required, power_of_two);
        lilv_nodes_free(required);
        lilv_node_free(power_of_two);
        if (needed)
            throw MissingFeature("LV2 plugin '" + name_ + "' <" + uri_ + "> requires feature <" +
                                 LV2_BUF_SIZE__powerOf2BlockLength + ">, but the block length " +
                                 std::to_string(block) + " is not a power of two");
    }

    instance_.reset(lilv_plugin_instantiate(plugin_, sample_rate, features_->for_instantiate()));
    if (!instance_)
        throw InstantiationError("LV2 plugin '" + name_ + "' <" + uri_ +
                                 "> failed to instantiate (its binary did not load, has no "
                                 "descriptor for this URI, or refused the sample rate " +
                                 std::to_string(static_cast<long>(sample_rate)) +
                                 " Hz or the features given)");
    try {
        connect_buffers();
        options_interface_ =
            lilv_instance_get_extension_data(instance_.get(), LV2_OPTIONS__interface);
        if (lilv_plugin_has_feature(plugin_, world_.nodes().state_load_default_state)) {
            if (LilvState* state = lilv_state_new_from_world(world_.lilv(), urids.map_feature(),
                                                             lilv_plugin_get_uri(plugin_))) {
                try {
                    restore(state);
                } catch (...) {
                    lilv_state_free(state);
                    throw;
                }
                lilv_state_free(state);
            }
        }
        lilv_instance_activate(instance_.get());
        plugin_active_ = true;
        const auto* work = static_cast<const LV2_Worker_Interface*>(
            lilv_instance_get_extension_data(instance_.get(), LV2_WORKER__interface));
        worker_.start(
            work, lilv_instance_get_handle(instance_.get()), [this] { log_.flush(); },
            pace_ == Pace::free_wheel ? Worker::Mode::synchronous : Worker::Mode::threaded);
        block_length_.store(block, std::memory_order_release);
    } catch (...) {
        worker_.stop();
        if (plugin_active_)
            lilv_instance_deactivate(instance_.get());
        throw;
    }
}

Instance::~Instance() {
    worker_.stop();
    // The process thread is gone (the backend stopped it): the last responses go to the plugin
    // here, so that what they carry (a plugin's new buffers) is its own to free at cleanup.
    worker_.deliver();
    if (plugin_active_)
        lilv_instance_deactivate(instance_.get());
    log_.flush();
}

void Instance::connect_buffers() {
    for (const PortInfo& port : ports_) {
        void* buffer = nullptr;
        if (port.kind == PortKind::control)
            buffer = &control_values_[port.index];
        else if (port.kind == PortKind::atom) {
            buffer = sequence(port.index);
            if (port.is_input())
                clear_input_sequence(sequence(port.index), atom_urids_);
            else
                prepare_output_sequence(sequence(port.index), atom_capacity_[port.index],
                                        atom_urids_);
        }
        lilv_instance_connect_port(instance_.get(), port.index, buffer);
    }
}

void Instance::silence_outputs(std::uint32_t frames, bool all_notes_off, PortIo& io) noexcept {
    MidiCounts counts;
    for (const PortInfo& port : ports_) {
        if (!port.is_output())
            continue;
        if (port.kind == PortKind::audio || port.kind == PortKind::cv) {
            if (float* buffer = io.audio(port.index, frames))
                std::fill_n(buffer, frames, 0.0f);
        } else if (port.kind == PortKind::atom) {
            LV2_Atom_Sequence* out = sequence(port.index);
            clear_input_sequence(out, atom_urids_); // an empty sequence
            if (all_notes_off && port.midi)
                for (std::uint8_t channel = 0; channel < 16; ++channel) {
                    const std::uint8_t message[3] = {static_cast<std::uint8_t>(0xB0 | channel), 123,
                                                     0};
                    append_midi(out, atom_capacity_[port.index], 0, message, sizeof message,
                                atom_urids_);
                }
            io.atom_out(port.index, out, atom_capacity_[port.index], frames, counts);
        }
    }
    if (counts.dropped != 0)
        midi_dropped_.fetch_add(counts.dropped, std::memory_order_relaxed);
}

void Instance::process(std::uint32_t frames, std::int64_t clock, PortIo& io) noexcept {
    in_process_.store(true, std::memory_order_seq_cst);
    if (pause_requests_.load(std::memory_order_seq_cst) > 0 ||
        frames != block_length_.load(std::memory_order_acquire)) {
        clock_known_ = false; // the plugin misses this period: tell it where the clock is next
        silence_outputs(frames, false, io);
        skipped_.fetch_add(1, std::memory_order_relaxed);
        in_process_.store(false, std::memory_order_seq_cst);
        return;
    }
    if (bypass_.load(std::memory_order_acquire)) {
        clock_known_ = false;
        while (const std::optional<ControlChange> change = controls_.try_pop())
            control_values_[change->index] = change->value;
        // All Notes Off in the first bypassed period only.
        silence_outputs(frames, !bypassing_, io);
        bypassing_ = true;
        in_process_.store(false, std::memory_order_seq_cst);
        return;
    }
    bypassing_ = false;
    const PluginLog::AudioThreadScope audio_thread;
    // When the clock is not where the plugin's last period left it, the plugin is told where it
    // is: a time:Position on each input that takes one.
    const bool activated_again = tell_clock_.exchange(false, std::memory_order_acquire);
    const bool clock_moved = activated_again || !clock_known_ || clock != next_clock_;
    clock_known_ = true;
    next_clock_ = clock + frames;
    LilvInstance* instance = instance_.get();

    while (const std::optional<ControlChange> change = controls_.try_pop())
        control_values_[change->index] = change->value;

    MidiCounts counts;
    for (const PortInfo& port : ports_) {
        switch (port.kind) {
        case PortKind::audio:
        case PortKind::cv:
            lilv_instance_connect_port(instance, port.index, io.audio(port.index, frames));
            break;
        case PortKind::atom:
            if (port.is_output()) {
                const std::uint32_t capacity = atom_capacity_[port.index];
                prepare_output_sequence(
                    sequence(port.index),
                    std::clamp<std::uint32_t>(io.atom_out_capacity(port.index, capacity),
                                              sizeof(LV2_Atom), capacity),
                    atom_urids_);
            } else {
                clear_input_sequence(sequence(port.index), atom_urids_);
                if (clock_moved && port.time_position)
                    append_position(sequence(port.index), atom_capacity_[port.index], clock,
                                    atom_urids_);
                if (patch_port_ == port.index)
                    append_patch_messages(sequence(port.index), atom_capacity_[port.index]);
                io.midi_in(port.index, sequence(port.index), atom_capacity_[port.index], counts);
            }
            break;
        default:
            break;
        }
    }

    lilv_instance_run(instance, frames);
    worker_.deliver();

    for (const PortInfo& port : ports_) {
        if (!port.is_output())
            continue;
        if (port.kind == PortKind::control)
            published_[port.index].store(control_values_[port.index], std::memory_order_relaxed);
        else if (port.kind == PortKind::atom)
            io.atom_out(port.index, sequence(port.index), atom_capacity_[port.index], frames,
                        counts);
    }
    if (counts.dropped != 0)
        midi_dropped_.fetch_add(counts.dropped, std::memory_order_relaxed);
    if (counts.not_midi != 0)
        not_midi_.fetch_add(counts.not_midi, std::memory_order_relaxed);
    periods_.fetch_add(1, std::memory_order_release);
    in_process_.store(false, std::memory_order_seq_cst);
}

void Instance::set_block_length(std::uint32_t frames) {
    if (frames == block_length_.load(std::memory_order_acquire) || frames == 0)
        return;
    const std::lock_guard instance_lock(instance_mutex_);
    const Pause pause(*this);
    const std::lock_guard work_lock(worker_.work_mutex());
    if (plugin_active_)
        lilv_instance_deactivate(instance_.get());
    plugin_active_ = false;
    features_->set_block_length(static_cast<std::int32_t>(frames));
    if (const auto* options = static_cast<const LV2_Options_Interface*>(options_interface_);
        options != nullptr && options->set != nullptr)
        options->set(lilv_instance_get_handle(instance_.get()), features_->options());
    lilv_instance_activate(instance_.get());
    plugin_active_ = true;
    // Activated, a plugin forgets where the host's clock was (the meter's time starts again).
    tell_clock_.store(true, std::memory_order_release);
    block_length_.store(frames, std::memory_order_release);
}

std::uint32_t Instance::index_of(const std::string& symbol) const {
    for (const PortInfo& port : ports_)
        if (port.symbol == symbol)
            return port.index;
    throw HostError("LV2 plugin '" + name_ + "' <" + uri_ + "> has no port '" + symbol + "'");
}

const PortInfo& Instance::port(const std::string& symbol) const {
    return ports_[index_of(symbol)];
}

void Instance::set_control(const std::string& symbol, float value) {
    set_control(index_of(symbol), value);
}

void Instance::set_control(std::uint32_t index, float value) {
    if (index >= ports_.size() || ports_[index].kind != PortKind::control ||
        !ports_[index].is_input())
        throw HostError("LV2 plugin '" + name_ + "': port " + std::to_string(index) +
                        (index < ports_.size() ? " ('" + ports_[index].symbol + "')" : "") +
                        " is not an input control port");
    const std::lock_guard lock(control_producer_);
    if (!controls_.try_push({index, value}))
        throw HostError("LV2 plugin '" + name_ + "': the control queue is full (" +
                        std::to_string(controls_.capacity()) +
                        " changes not taken by the process thread: is JACK running?)");
    published_[index].store(value, std::memory_order_relaxed);
}

float Instance::control(const std::string& symbol) const {
    return control(index_of(symbol));
}

float Instance::control(std::uint32_t index) const {
    if (index >= ports_.size() || ports_[index].kind != PortKind::control)
        throw HostError("LV2 plugin '" + name_ + "': port " + std::to_string(index) +
                        " is not a control port");
    return published_[index].load(std::memory_order_relaxed);
}

} // namespace duet::host
