#include "jack/client.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>

#include <sys/resource.h>

namespace duet::jack {
namespace {

/// The latest records of a ring the process thread writes (record n at n % N), oldest first:
/// at most N of the `count` written.
template <typename Record, std::size_t N, typename Read>
auto latest(const std::array<Record, N>& ring, std::uint64_t count, Read read) {
    std::vector<decltype(read(ring[0]))> out;
    const std::uint64_t kept = std::min<std::uint64_t>(count, N);
    out.reserve(kept);
    for (std::uint64_t i = count - kept; i < count; ++i)
        out.push_back(read(ring[i % N]));
    return out;
}

std::string server_label(const std::string& server) {
    return server.empty() ? std::string("the default JACK server") : "JACK server '" + server + "'";
}

// Turns jack_client_open's status bits into words, most telling first.
std::string explain(jack_status_t status) {
    struct Meaning {
        int bit;
        const char* text;
    };
    static constexpr Meaning meanings[] = {
        {JackServerFailed, "no server is running under that name"},
        {JackServerError, "the server failed to answer"},
        {JackShmFailure, "shared memory could not be set up"},
        {JackVersionError, "the server speaks another protocol version"},
        {JackInitFailure, "the client could not be initialised"},
        {JackInvalidOption, "an option was invalid"},
        {JackNameNotUnique, "the client name is taken"},
        {JackNoSuchClient, "no such client"},
        {JackLoadFailure, "an internal client failed to load"},
        {JackBackendError, "the server's backend failed"},
        {JackClientZombie, "the client was zombified"},
    };
    std::string text;
    for (const Meaning& meaning : meanings) {
        if (status & meaning.bit)
            text += (text.empty() ? "" : "; ") + std::string(meaning.text);
    }
    if (text.empty())
        text = "unknown failure";
    char code[16];
    std::snprintf(code, sizeof code, "0x%x", static_cast<unsigned>(status));
    return text + " (JACK status " + code + ")";
}

} // namespace

std::string Port::name() const {
    return jack_port_name(port_);
}

Client::Client(const std::string& name, const std::string& server) : server_(server) {
    const auto options =
        static_cast<jack_options_t>(JackNoStartServer | (server.empty() ? 0 : JackServerName));
    jack_status_t status{};
    client_ = server.empty() ? jack_client_open(name.c_str(), options, &status)
                             : jack_client_open(name.c_str(), options, &status, server.c_str());
    if (client_ == nullptr)
        throw JackError("cannot open JACK client '" + name + "' on " + server_label(server) + ": " +
                        explain(status));
    name_ = jack_get_client_name(client_);
    jack_on_info_shutdown(client_, &Client::on_shutdown, this);
    if (jack_set_xrun_callback(client_, &Client::on_xrun, this) != 0) {
        jack_client_close(client_);
        throw JackError(describe() + " cannot watch for xruns");
    }
}

Client::~Client() {
    deactivate();
    jack_client_close(client_);
}

void Client::on_shutdown(jack_status_t, const char* reason, void* self) noexcept {
    auto& client = *static_cast<Client*>(self);
    if (reason != nullptr) {
        const std::size_t length =
            std::min(std::strlen(reason), client.shutdown_reason_.size() - 1);
        std::memcpy(client.shutdown_reason_.data(), reason, length);
        client.shutdown_reason_[length] = '\0';
    }
    client.alive_.store(false, std::memory_order_release);
}

namespace {
/// This thread's CPU time, ns (0 where the clock cannot be read).
std::uint64_t thread_cpu_ns() noexcept {
    timespec now{};
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now) != 0)
        return 0;
    return static_cast<std::uint64_t>(now.tv_sec) * 1'000'000'000u +
           static_cast<std::uint64_t>(now.tv_nsec);
}

/// The times this thread has given up the CPU on its own (blocked, slept), so far.
long voluntary_switches() noexcept {
    rusage usage{};
    return getrusage(RUSAGE_THREAD, &usage) == 0 ? usage.ru_nvcsw : 0;
}
} // namespace

void Client::CallbackClock::add(std::uint64_t took_ns, double period_ns) noexcept {
    // One writer: plain loads and stores of the atomics, no read-modify-write.
    const auto relaxed = std::memory_order_relaxed;
    busy_ns.store(busy_ns.load(relaxed) + took_ns, relaxed);
    if (took_ns > longest_ns.load(relaxed))
        longest_ns.store(took_ns, relaxed);
    if (static_cast<double>(took_ns) > period_ns)
        over_period.store(over_period.load(relaxed) + 1, relaxed);
}

CallbackTimes Client::CallbackClock::read(std::uint64_t calls) const noexcept {
    CallbackTimes times;
    times.over_period = over_period.load(std::memory_order_relaxed);
    times.longest = static_cast<double>(longest_ns.load(std::memory_order_relaxed)) * 1e-9;
    if (calls > 0)
        times.mean = static_cast<double>(busy_ns.load(std::memory_order_relaxed)) * 1e-9 /
                     static_cast<double>(calls);
    return times;
}

int Client::on_process(jack_nframes_t frames, void* self) noexcept {
    auto* client = static_cast<Client*>(self);
    const auto began = std::chrono::steady_clock::now();
    client->note_skip(jack_last_frame_time(client->client_), frames, began);
    const long switches_before = voluntary_switches();
    const std::uint64_t cpu_began = thread_cpu_ns();
    client->handler_->process(frames);
    const std::uint64_t cpu_took = thread_cpu_ns() - cpu_began;
    const bool blocked = voluntary_switches() != switches_before;
    const auto took =
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::steady_clock::now() - began)
                                       .count());
    const double period_ns = client->period_ns_per_frame_ * static_cast<double>(frames);
    client->wall_.add(took, period_ns);
    client->work_.add(cpu_took, period_ns);
    // One writer: plain loads and stores of the counters.
    const auto count = [](std::atomic<std::uint64_t>& counter) {
        counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    };
    if (blocked)
        count(client->blocked_);
    if (static_cast<double>(cpu_took) > period_ns ||
        (blocked && static_cast<double>(took) > period_ns)) {
        const std::uint64_t n = client->late_by_itself_.load(std::memory_order_relaxed);
        LateRecord& r = client->late_log_[n % kLateKept];
        r.began_ns.store(
            std::chrono::duration_cast<std::chrono::nanoseconds>(began.time_since_epoch()).count(),
            std::memory_order_relaxed);
        r.work_ns.store(cpu_took, std::memory_order_relaxed);
        r.wall_ns.store(took, std::memory_order_relaxed);
        client->late_by_itself_.store(n + 1, std::memory_order_release);
    }
    // Published last, so that a reader's mean never counts a call whose time is not yet added.
    client->calls_.store(client->calls_.load(std::memory_order_relaxed) + 1,
                         std::memory_order_release);
    return 0;
}

void Client::note_skip(jack_nframes_t start, jack_nframes_t frames,
                       std::chrono::steady_clock::time_point began) noexcept {
    // Frame times wrap at 2^32: the distance is taken modulo it, and a distance of 2^31 or more
    // (a period beginning before the last one ended, which JACK's exact frame times never give)
    // is no skip.
    const jack_nframes_t ahead = start - next_frame_;
    const bool skipped = ran_ && ahead != 0 && ahead < (jack_nframes_t{1} << 31);
    if (skipped) {
        const std::uint64_t n = skips_.load(std::memory_order_relaxed);
        SkipRecord& r = skip_log_[n % kSkipsKept];
        r.from.store(next_frame_, std::memory_order_relaxed);
        r.frames.store(ahead, std::memory_order_relaxed);
        r.noticed_ns.store(
            std::chrono::duration_cast<std::chrono::nanoseconds>(began.time_since_epoch()).count(),
            std::memory_order_relaxed);
        frames_skipped_.store(frames_skipped_.load(std::memory_order_relaxed) + ahead,
                              std::memory_order_relaxed);
        skips_.store(n + 1, std::memory_order_release);
    }
    next_frame_ = start + frames;
    ran_ = true;
}

ProcessTiming Client::process_timing() const {
    ProcessTiming timing;
    timing.calls = calls_.load(std::memory_order_acquire);
    timing.wall = wall_.read(timing.calls);
    timing.work = work_.read(timing.calls);
    timing.blocked = blocked_.load(std::memory_order_relaxed);
    timing.late_by_itself = late_by_itself_.load(std::memory_order_acquire);
    timing.latest_late = latest(late_log_, timing.late_by_itself, [](const LateRecord& r) {
        return LateCallback{static_cast<double>(r.began_ns.load(std::memory_order_relaxed)) * 1e-9,
                            static_cast<double>(r.work_ns.load(std::memory_order_relaxed)) * 1e-9,
                            static_cast<double>(r.wall_ns.load(std::memory_order_relaxed)) * 1e-9};
    });
    timing.skips = skips_.load(std::memory_order_acquire);
    timing.frames_skipped = frames_skipped_.load(std::memory_order_relaxed);
    timing.latest_skips = latest(skip_log_, timing.skips, [](const SkipRecord& r) {
        return SkippedCycles{
            r.from.load(std::memory_order_relaxed), r.frames.load(std::memory_order_relaxed),
            static_cast<double>(r.noticed_ns.load(std::memory_order_relaxed)) * 1e-9};
    });
    return timing;
}

int Client::on_xrun(void* self) noexcept {
    static_cast<Client*>(self)->xruns_.fetch_add(1, std::memory_order_release);
    return 0;
}

std::string Client::shutdown_reason() const {
    if (alive())
        return {};
    return shutdown_reason_.data();
}

std::string Client::describe() const {
    return "JACK client '" + name_ + "' on " + server_label(server_);
}

void Client::require_alive(const char* action) const {
    if (alive())
        return;
    const std::string reason = shutdown_reason();
    throw JackError(std::string("cannot ") + action + ": the server of " + describe() +
                    " has shut down" + (reason.empty() ? "" : " (" + reason + ")"));
}

Port Client::register_port(const std::string& port_name, const char* type, unsigned long flags) {
    require_alive("register a port");
    jack_port_t* port = jack_port_register(client_, port_name.c_str(), type, flags, 0);
    if (port == nullptr)
        throw JackError(describe() + " cannot register port '" + port_name + "'");
    return Port(port);
}

Port Client::register_midi_input(const std::string& port_name) {
    return register_port(port_name, JACK_DEFAULT_MIDI_TYPE, JackPortIsInput);
}

Port Client::register_midi_output(const std::string& port_name) {
    return register_port(port_name, JACK_DEFAULT_MIDI_TYPE, JackPortIsOutput);
}

Port Client::register_audio_input(const std::string& port_name) {
    return register_port(port_name, JACK_DEFAULT_AUDIO_TYPE, JackPortIsInput);
}

Port Client::register_audio_output(const std::string& port_name) {
    return register_port(port_name, JACK_DEFAULT_AUDIO_TYPE, JackPortIsOutput);
}

void Client::activate(ProcessHandler& handler) {
    require_alive("activate");
    if (active_)
        throw JackError(describe() + " is already active");
    handler_ = &handler;
    ran_ = false;
    period_ns_per_frame_ = 1e9 / static_cast<double>(sample_rate());
    if (jack_set_process_callback(client_, &Client::on_process, this) != 0)
        throw JackError(describe() + " cannot set its process callback");
    if (jack_activate(client_) != 0)
        throw JackError(describe() + " cannot be activated");
    active_ = true;
}

void Client::deactivate() noexcept {
    if (active_ && alive())
        jack_deactivate(client_);
    active_ = false;
}

jack_nframes_t Client::sample_rate() const {
    require_alive("read the sample rate");
    return jack_get_sample_rate(client_);
}

jack_nframes_t Client::buffer_size() const {
    require_alive("read the buffer size");
    return jack_get_buffer_size(client_);
}

jack_nframes_t Client::frame_time() const {
    require_alive("read the frame time");
    return jack_frame_time(client_);
}

void Client::connect(const std::string& source, const std::string& destination) {
    require_alive("connect ports");
    for (const std::string* port : {&source, &destination}) {
        if (jack_port_by_name(client_, port->c_str()) == nullptr)
            throw JackError("cannot connect '" + source + "' to '" + destination +
                            "': " + describe() + " sees no port named '" + *port + "'");
    }
    const int result = jack_connect(client_, source.c_str(), destination.c_str());
    if (result != 0 && result != EEXIST)
        throw JackError("cannot connect '" + source + "' to '" + destination + "' through " +
                        describe() + " (error " + std::to_string(result) + ")");
}

bool Client::connected(const std::string& source, const std::string& destination) const {
    require_alive("query connections");
    const jack_port_t* port = jack_port_by_name(client_, source.c_str());
    return port != nullptr && jack_port_connected_to(port, destination.c_str()) != 0;
}

void Client::disconnect(const std::string& source, const std::string& destination) {
    require_alive("disconnect ports");
    if (!connected(source, destination))
        return;
    const int result = jack_disconnect(client_, source.c_str(), destination.c_str());
    if (result != 0)
        throw JackError("cannot disconnect '" + source + "' from '" + destination + "' through " +
                        describe() + " (error " + std::to_string(result) + ")");
}

std::vector<std::string> Client::connections_of(const std::string& port) const {
    require_alive("query connections");
    std::vector<std::string> names;
    const jack_port_t* p = jack_port_by_name(client_, port.c_str());
    if (p == nullptr)
        return names;
    const char** others = jack_port_get_all_connections(client_, p);
    for (const char** o = others; o != nullptr && *o != nullptr; ++o)
        names.emplace_back(*o);
    if (others != nullptr)
        jack_free(others);
    return names;
}

} // namespace duet::jack
