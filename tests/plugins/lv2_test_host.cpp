#include "lv2_test_host.hpp"

#include "support/allocation/allocation_counter.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <lv2/atom/forge.h>
#include <lv2/atom/util.h>
#include <lv2/core/lv2.h>
#include <lv2/log/log.h>
#include <lv2/midi/midi.h>
#include <lv2/state/state.h>
#include <lv2/time/time.h>
#include <lv2/urid/urid.h>

namespace duet::test {

namespace {
const char* lv2_path() {
    const char* path = std::getenv("LV2_PATH");
    return path != nullptr ? path : "";
}

using State = std::unique_ptr<LilvState, decltype(&lilv_state_free)>;
} // namespace

// ---- message queue --------------------------------------------------------------------------

bool Lv2TestHost::MessageQueue::push(std::uint32_t size, const void* data) noexcept {
    if (count_ == sizes_.size() || bytes_.size() - used_ < size)
        return false;
    std::memcpy(bytes_.data() + used_, data, size);
    used_ += size;
    sizes_[count_++] = size;
    return true;
}

template <class Visit>
void Lv2TestHost::MessageQueue::drain(Visit visit) {
    // Copy out first: visiting may push onto another queue, never onto this one.
    const std::size_t count = count_;
    std::size_t offset = 0;
    for (std::size_t i = 0; i < count; ++i) {
        visit(sizes_[i], bytes_.data() + offset);
        offset += sizes_[i];
    }
    count_ = used_ = 0;
}

// ---- construction ---------------------------------------------------------------------------

Lv2TestHost::Lv2TestHost(const std::string& plugin_uri, Options options) : options_(options) {
    if (*lv2_path() == '\0')
        setenv("LV2_PATH", (binary_dir() / "lv2").c_str(), 1);
    world_ = lilv_world_new();
    if (!options_.lv2_path.empty()) {
        LilvNode* path = lilv_new_string(world_, options_.lv2_path.c_str());
        lilv_world_set_option(world_, LILV_OPTION_LV2_PATH, path);
        lilv_node_free(path);
    }
    lilv_world_load_all(world_);
    LilvNode* uri = lilv_new_uri(world_, plugin_uri.c_str());
    plugin_ = lilv_plugins_get_by_uri(lilv_world_get_all_plugins(world_), uri);
    lilv_node_free(uri);
    if (plugin_ == nullptr) {
        lilv_world_free(world_);
        throw std::runtime_error(
            "Lv2TestHost: plugin <" + plugin_uri + "> not found on LV2_PATH=" +
            (options_.lv2_path.empty() ? std::string(lv2_path()) : options_.lv2_path));
    }

    if (options_.urid_map) {
        features_.push_back({LV2_URID__map, &map_});
        features_.push_back({LV2_URID__unmap, &unmap_});
    }
    if (options_.worker)
        features_.push_back({LV2_WORKER__schedule, &schedule_});
    if (options_.log)
        features_.push_back({LV2_LOG__log, &log_});
    for (const LV2_Feature& feature : features_)
        feature_pointers_.push_back(&feature);
    feature_pointers_.push_back(nullptr);

    instance_ = lilv_plugin_instantiate(plugin_, options_.sample_rate, feature_pointers_.data());
    if (instance_ == nullptr) {
        lilv_world_free(world_);
        std::string said;
        for (const std::string& message : log_messages_)
            said += " " + message;
        throw InstantiationError("Lv2TestHost: <" + plugin_uri + "> did not instantiate" +
                                 (said.empty() ? std::string() : ";" + said));
    }
    if (options_.worker)
        worker_ = static_cast<const LV2_Worker_Interface*>(
            lilv_instance_get_extension_data(instance_, LV2_WORKER__interface));

    const std::uint32_t count = lilv_plugin_get_num_ports(plugin_);
    std::vector<float> defaults(count);
    lilv_plugin_get_port_ranges_float(plugin_, nullptr, nullptr, defaults.data());
    LilvNode* input_class = lilv_new_uri(world_, LV2_CORE__InputPort);
    LilvNode* atom_class = lilv_new_uri(world_, LV2_ATOM__AtomPort);
    for (std::uint32_t i = 0; i < count; ++i) {
        const LilvPort* lilv_port = lilv_plugin_get_port_by_index(plugin_, i);
        Port& p = ports_[lilv_node_as_string(lilv_port_get_symbol(plugin_, lilv_port))];
        p.index = i;
        p.input = lilv_port_is_a(plugin_, lilv_port, input_class);
        p.atom = lilv_port_is_a(plugin_, lilv_port, atom_class);
        if (p.atom) {
            p.offset = p.input ? options_.input_offset : 0;
            p.atom_buffer.assign((options_.atom_capacity + p.offset) / sizeof(std::uint64_t) + 1,
                                 0);
            p.output_capacity = options_.atom_capacity;
            lilv_instance_connect_port(instance_, i, p.sequence());
        } else {
            p.control = std::isnan(defaults[i]) ? 0.0f : defaults[i];
            lilv_instance_connect_port(instance_, i, &p.control);
        }
    }
    lilv_node_free(input_class);
    lilv_node_free(atom_class);
}

Lv2TestHost::~Lv2TestHost() {
    deactivate();
    lilv_instance_free(instance_);
    lilv_world_free(world_);
}

bool Lv2TestHost::instantiates(const std::string& plugin_uri, Options options) {
    try {
        Lv2TestHost host(plugin_uri, options);
        return true;
    } catch (const InstantiationError&) {
        return false;
    }
}

// ---- features -------------------------------------------------------------------------------

LV2_URID Lv2TestHost::map(const char* uri) {
    return map_uri(this, uri);
}

LV2_URID Lv2TestHost::map_uri(LV2_URID_Map_Handle handle, const char* uri) {
    auto& host = *static_cast<Lv2TestHost*>(handle);
    const auto [it, inserted] = host.urids_.try_emplace(uri, 0);
    if (inserted) {
        host.uris_.emplace_back(uri);
        it->second = static_cast<LV2_URID>(host.uris_.size());
    }
    return it->second;
}

const char* Lv2TestHost::unmap_uri(LV2_URID_Unmap_Handle handle, LV2_URID urid) {
    const auto& host = *static_cast<Lv2TestHost*>(handle);
    return urid >= 1 && urid <= host.uris_.size() ? host.uris_[urid - 1].c_str() : nullptr;
}

LV2_Worker_Status Lv2TestHost::schedule_work(LV2_Worker_Schedule_Handle handle, std::uint32_t size,
                                             const void* data) {
    auto& host = *static_cast<Lv2TestHost*>(handle);
    return host.requests_.push(size, data) ? LV2_WORKER_SUCCESS : LV2_WORKER_ERR_NO_SPACE;
}

LV2_Worker_Status Lv2TestHost::respond(LV2_Worker_Respond_Handle handle, std::uint32_t size,
                                       const void* data) {
    auto& host = *static_cast<Lv2TestHost*>(handle);
    return host.responses_.push(size, data) ? LV2_WORKER_SUCCESS : LV2_WORKER_ERR_NO_SPACE;
}

int Lv2TestHost::log_printf(LV2_Log_Handle handle, LV2_URID type, const char* format, ...) {
    va_list args;
    va_start(args, format);
    const int written = log_vprintf(handle, type, format, args);
    va_end(args);
    return written;
}

int Lv2TestHost::log_vprintf(LV2_Log_Handle handle, LV2_URID, const char* format, va_list args) {
    auto& host = *static_cast<Lv2TestHost*>(handle);
    va_list measure;
    va_copy(measure, args);
    const int length = std::vsnprintf(nullptr, 0, format, measure);
    va_end(measure);
    if (length < 0)
        return length;
    std::string message(static_cast<std::size_t>(length) + 1, '\0');
    std::vsnprintf(message.data(), message.size(), format, args);
    message.pop_back();
    host.log_messages_.push_back(std::move(message));
    return length;
}

// ---- state ----------------------------------------------------------------------------------

const void* Lv2TestHost::port_value(const char* symbol, void* user_data, std::uint32_t* size,
                                    std::uint32_t* type) {
    // Called from lilv's C code: nothing may throw here.
    auto& host = *static_cast<Lv2TestHost*>(user_data);
    const auto it = host.ports_.find(symbol);
    if (it == host.ports_.end() || it->second.atom) {
        *size = 0;
        *type = 0;
        return nullptr;
    }
    *size = sizeof(float);
    *type = host.urids_.at(LV2_ATOM__Float);
    return &it->second.control;
}

void Lv2TestHost::set_port_value(const char* symbol, void* user_data, const void* value,
                                 std::uint32_t size, std::uint32_t type) {
    // Called from lilv's C code: a problem is noted, and restore_state() throws it afterwards.
    auto& host = *static_cast<Lv2TestHost*>(user_data);
    const auto it = host.ports_.find(symbol);
    if (it == host.ports_.end() || it->second.atom || type != host.urids_.at(LV2_ATOM__Float) ||
        size != sizeof(float)) {
        host.restore_problem_ = std::string("port '") + symbol + "' restored with a bad value";
        return;
    }
    std::memcpy(&it->second.control, value, sizeof(float));
}

std::string Lv2TestHost::save_state(const std::string& uri) {
    map(LV2_ATOM__Float); // mapped here, so that port_value() only looks it up
    const State state(lilv_state_new_from_instance(
                          plugin_, instance_, &map_, nullptr, nullptr, nullptr, nullptr, port_value,
                          this, LV2_STATE_IS_POD | LV2_STATE_IS_PORTABLE, features()),
                      lilv_state_free);
    if (!state)
        throw std::runtime_error("Lv2TestHost: lilv could not save the plugin's state");
    char* text = lilv_state_to_string(world_, &map_, &unmap_, state.get(), uri.c_str(), nullptr);
    if (text == nullptr)
        throw std::runtime_error("Lv2TestHost: lilv could not write the state as Turtle");
    std::string turtle(text);
    lilv_free(text);
    return turtle;
}

void Lv2TestHost::restore_state(const std::string& turtle, bool ports) {
    const State state(lilv_state_new_from_string(world_, &map_, turtle.c_str()), lilv_state_free);
    if (!state)
        throw std::runtime_error("Lv2TestHost: lilv could not read the state:\n" + turtle);
    map(LV2_ATOM__Float); // mapped here, so that the callbacks only look it up
    restore_problem_.clear();
    lilv_state_restore(state.get(), instance_, ports ? set_port_value : nullptr, this, 0,
                       features());
    if (!restore_problem_.empty())
        throw std::runtime_error("Lv2TestHost: " + restore_problem_);
}

// ---- ports ----------------------------------------------------------------------------------

Lv2TestHost::Port& Lv2TestHost::port(const std::string& symbol) {
    const auto it = ports_.find(symbol);
    if (it == ports_.end())
        throw std::invalid_argument("Lv2TestHost: the plugin has no port '" + symbol + "'");
    return it->second;
}

float& Lv2TestHost::control(const std::string& symbol) {
    Port& p = port(symbol);
    if (p.atom)
        throw std::invalid_argument("Lv2TestHost: port '" + symbol + "' is not a control port");
    return p.control;
}

void Lv2TestHost::set_output_capacity(const std::string& symbol, std::uint32_t bytes) {
    Port& p = port(symbol);
    if (!p.atom || p.input || bytes > options_.atom_capacity)
        throw std::invalid_argument("Lv2TestHost: cannot give '" + symbol + "' " +
                                    std::to_string(bytes) + " bytes");
    p.output_capacity = bytes;
}

void Lv2TestHost::queue_midi(const std::string& symbol, std::uint64_t frame,
                             std::span<const std::uint8_t> bytes) {
    if (bytes.empty() || bytes.size() > 3)
        throw std::invalid_argument("Lv2TestHost: bad MIDI message for '" + symbol + "'");
    queue_atom(symbol, frame, map(LV2_MIDI__MidiEvent), bytes);
}

void Lv2TestHost::queue_atom(const std::string& symbol, std::uint64_t frame, LV2_URID type,
                             std::span<const std::uint8_t> body) {
    const Port& p = port(symbol);
    if (!p.atom || !p.input || frame < clock_)
        throw std::invalid_argument("Lv2TestHost: cannot queue an atom for '" + symbol + "'");
    QueuedAtom atom{frame, symbol, type, std::vector<std::uint8_t>(body.begin(), body.end())};
    const auto later = std::upper_bound(
        queued_.begin(), queued_.end(), frame,
        [](std::uint64_t f, const QueuedAtom& queued) { return f < queued.frame; });
    queued_.insert(later, std::move(atom));
}

void Lv2TestHost::queue_position(const std::string& symbol, std::uint64_t frame) {
    // Written with LV2's forge, as hosts such as jalv write it.
    std::array<std::uint64_t, 16> buffer{};
    LV2_Atom_Forge forge;
    lv2_atom_forge_init(&forge, &map_);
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

// ---- running --------------------------------------------------------------------------------

void Lv2TestHost::activate() {
    if (active_)
        return;
    lilv_instance_activate(instance_);
    active_ = true;
    clock_ = 0;
}

void Lv2TestHost::deactivate() {
    if (!active_)
        return;
    lilv_instance_deactivate(instance_);
    active_ = false;
}

void Lv2TestHost::prepare_buffers(std::uint32_t frames) {
    const LV2_URID sequence_type = map(LV2_ATOM__Sequence);
    const LV2_URID chunk_type = map(LV2_ATOM__Chunk);
    for (auto& [symbol, p] : ports_) {
        if (!p.atom)
            continue;
        LV2_Atom_Sequence* sequence = p.sequence();
        if (!p.input) {
            sequence->atom.type = chunk_type;
            sequence->atom.size = p.output_capacity;
            continue;
        }
        sequence->atom.type = sequence_type;
        sequence->atom.size = sizeof(LV2_Atom_Sequence_Body);
        sequence->body.unit = 0;
        sequence->body.pad = 0;
    }
    auto due = queued_.begin();
    for (; due != queued_.end() && due->frame < clock_ + frames; ++due) {
        // An event is its header and its body, in 8-byte words (the append pads it).
        std::vector<std::uint64_t> event((sizeof(LV2_Atom_Event) + due->body.size() + 7) / 8);
        auto* header = reinterpret_cast<LV2_Atom_Event*>(event.data());
        header->time.frames =
            due->frame < clock_ ? 0 : static_cast<std::int64_t>(due->frame - clock_);
        header->body.type = due->type;
        header->body.size = static_cast<std::uint32_t>(due->body.size());
        std::copy(due->body.begin(), due->body.end(), reinterpret_cast<std::uint8_t*>(header + 1));
        Port& p = port(due->symbol);
        if (lv2_atom_sequence_append_event(p.sequence(), options_.atom_capacity, header) == nullptr)
            throw std::runtime_error("Lv2TestHost: the input buffer of '" + due->symbol +
                                     "' is full");
    }
    queued_.erase(queued_.begin(), due);
}

void Lv2TestHost::collect_outputs() {
    const LV2_URID sequence_type = map(LV2_ATOM__Sequence);
    for (auto& [symbol, p] : ports_) {
        if (!p.atom || p.input || p.sequence()->atom.type != sequence_type)
            continue;
        LV2_ATOM_SEQUENCE_FOREACH(p.sequence(), event) {
            const auto* begin = reinterpret_cast<const std::uint8_t*>(&event->body);
            p.collected.push_back(
                {clock_ + static_cast<std::uint64_t>(event->time.frames),
                 std::vector<std::uint8_t>(begin, begin + sizeof(LV2_Atom) + event->body.size)});
        }
    }
}

void Lv2TestHost::do_work() {
    if (worker_ == nullptr)
        return;
    requests_.drain([this](std::uint32_t size, const void* data) {
        worker_->work(lilv_instance_get_handle(instance_), respond, this, size, data);
        ++work_done_;
    });
    CountAllocations audio_thread(CountAllocations::Threads::this_thread);
    responses_.drain([this](std::uint32_t size, const void* data) {
        worker_->work_response(lilv_instance_get_handle(instance_), size, data);
    });
    if (worker_->end_run != nullptr)
        worker_->end_run(lilv_instance_get_handle(instance_));
    allocations_ += audio_thread.count();
}

void Lv2TestHost::run(std::uint64_t frames, std::uint32_t period) {
    if (!active_)
        throw std::logic_error("Lv2TestHost: run() before activate()");
    for (std::uint64_t done = 0; done < frames;) {
        const auto n = static_cast<std::uint32_t>(std::min<std::uint64_t>(period, frames - done));
        prepare_buffers(n);
        {
            CountAllocations audio_thread(CountAllocations::Threads::this_thread);
            lilv_instance_run(instance_, n);
            allocations_ += audio_thread.count();
        }
        collect_outputs();
        do_work();
        clock_ += n;
        done += n;
    }
}

std::vector<Lv2TestHost::OutputAtom> Lv2TestHost::take_output(const std::string& symbol) {
    Port& p = port(symbol);
    std::vector<OutputAtom> taken;
    taken.swap(p.collected);
    return taken;
}

} // namespace duet::test
