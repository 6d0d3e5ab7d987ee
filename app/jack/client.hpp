#pragma once

#include "jack/jack_error.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <jack/jack.h>

namespace duet::jack {

/// What a client's process thread runs once per period. Implementations are real-time code: no
/// allocation, locks, I/O or exceptions.
class ProcessHandler {
public:
    /// Handles one period of `frames` frames.
    virtual void process(jack_nframes_t frames) noexcept = 0;

protected:
    ~ProcessHandler() = default;
};

/// A port registered by a Client; valid as long as that client.
class Port {
public:
    /// The full name other clients connect to, "client:port".
    std::string name() const;
    /// This period's buffer (process thread only).
    void* buffer(jack_nframes_t frames) const noexcept {
        return jack_port_get_buffer(port_, frames);
    }

private:
    friend class Client;
    explicit Port(jack_port_t* port) : port_(port) {}
    jack_port_t* port_;
};

/// How long a client's process callbacks took, measured one way (CallbackClock).
struct CallbackTimes {
    std::uint64_t over_period = 0; ///< callbacks that took longer than their period
    double longest = 0.0;          ///< s
    double mean = 0.0;             ///< s
};

/// One callback that made its cycle late by itself, as ProcessTiming::late_by_itself counts it.
struct LateCallback {
    double began = 0.0; ///< s on std::chrono::steady_clock (CLOCK_MONOTONIC): when it began
    double work = 0.0;  ///< s, by the thread's CPU clock
    double wall = 0.0;  ///< s, by the wall clock
};

/// Cycles a client did not run: the server started them while it was still in an earlier
/// callback, or it was kept from its turn (a cycle the server gave up, the machine stalled), so
/// its next callback began further on than its last one ended. MIDI that reached its inputs
/// only in those cycles never came to it.
struct SkippedCycles {
    jack_nframes_t from = 0;   ///< the first frame not run (a frame time: it wraps at 2^32)
    jack_nframes_t frames = 0; ///< how many frames from there
    double noticed = 0.0;      ///< s on std::chrono::steady_clock: the callback after them began
};

/// How long a client's process callbacks took since it was activated, two ways:
/// - `wall`: by the wall clock from their first line to their last, time the thread was not
///   running (preempted, or its virtual CPU stalled) included;
/// - `work`: by the thread's own CPU clock, the callback's work alone.
/// A callback that overran its period by its own work, or that overran it and blocked (waited for
/// a lock, for I/O, for a page brought in), made its cycle late itself (`late_by_itself`); one
/// that overran only by the wall clock was kept from running by the machine. (On a virtual
/// machine a stalled virtual CPU's time is charged to the thread it stalled, so even the work
/// clock can hold the machine's time.)
struct ProcessTiming {
    std::uint64_t calls = 0;
    CallbackTimes wall;
    CallbackTimes work;
    std::uint64_t blocked = 0;        ///< callbacks in which the thread gave up the CPU on its own
    std::uint64_t late_by_itself = 0; ///< callbacks over their period by work, or blocked and over
    /// The latest of those (at most Client::kLateKept), oldest first: when each came, to set
    /// beside what else the machine did then. Read while the client runs, a record being written
    /// over at that moment may mix two callbacks; read after deactivate() they are exact.
    std::vector<LateCallback> latest_late;
    /// Times the client's callbacks skipped cycles, and the frames skipped in all.
    std::uint64_t skips = 0;
    std::uint64_t frames_skipped = 0;
    /// The latest skips (at most Client::kSkipsKept), oldest first, read as latest_late is.
    std::vector<SkippedCycles> latest_skips;
};

/// A JACK client: opened on construction (never starting a server), closed on destruction.
///
/// When the server shuts down underneath it, the client is marked dead (`alive()` turns false,
/// `shutdown_reason()` says why); later requests that need the server throw JackError, and
/// destruction still releases everything.
class Client {
public:
    /// Late-by-itself callbacks whose times are kept (ProcessTiming::latest_late).
    static constexpr std::size_t kLateKept = 64;
    /// Skips whose frames are kept (ProcessTiming::latest_skips).
    static constexpr std::size_t kSkipsKept = 1024;

    /// Opens client `name` on server `server` (empty: the default server, or $JACK_DEFAULT_SERVER).
    /// Throws JackError naming both when the server is not running or refuses the client.
    explicit Client(const std::string& name, const std::string& server = {});
    ~Client();

    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    /// The name the server gave this client (JACK may append a suffix to make it unique).
    const std::string& name() const { return name_; }
    /// The server asked for, empty for the default one.
    const std::string& server() const { return server_; }

    /// Registers a MIDI input or output port called `port_name`. Throws JackError on failure.
    Port register_midi_input(const std::string& port_name);
    Port register_midi_output(const std::string& port_name);
    /// Registers an audio input or output port called `port_name`. Throws JackError on failure.
    Port register_audio_input(const std::string& port_name);
    Port register_audio_output(const std::string& port_name);

    /// Starts calling `handler` every period. Register ports and preallocate state first;
    /// `handler` must outlive the activation (see deactivate()). Throws JackError on failure or if
    /// the client is already active.
    void activate(ProcessHandler& handler);
    /// Stops the process callbacks; when it returns, the handler is no longer running. Does
    /// nothing if the client is inactive or its server is gone.
    void deactivate() noexcept;

    jack_nframes_t sample_rate() const;
    jack_nframes_t buffer_size() const;
    /// The server's estimate of the current frame time (wraps at 2^32 frames).
    jack_nframes_t frame_time() const;

    /// Connects output port `source` to input port `destination` (full names). Connecting an
    /// existing connection again succeeds. Throws JackError naming both ports on failure.
    void connect(const std::string& source, const std::string& destination);
    /// Whether the server's graph has `source` connected to `destination` (full names).
    bool connected(const std::string& source, const std::string& destination) const;
    /// Disconnects `source` from `destination`; nothing when they are not connected or a port is
    /// gone. Throws JackError when the server refuses.
    void disconnect(const std::string& source, const std::string& destination);
    /// The full names of the ports connected to `port` (empty when it has none or is unknown).
    std::vector<std::string> connections_of(const std::string& port) const;

    /// How many xruns the server has reported since this client opened. In a period with an
    /// xrun, clients may run late and see the next period's frame time.
    std::size_t xruns() const noexcept { return xruns_.load(std::memory_order_acquire); }
    /// The process callbacks' timing since activate() (any thread but the process thread: it
    /// allocates).
    ProcessTiming process_timing() const;

    /// False once the server has shut down or dropped this client.
    bool alive() const noexcept { return alive_.load(std::memory_order_acquire); }
    /// Why the server shut down, as it said; empty while alive.
    std::string shutdown_reason() const;

    /// The raw handle, for JACK calls this class does not wrap (process thread: timing queries).
    jack_client_t* handle() const noexcept { return client_; }

private:
    static void on_shutdown(jack_status_t code, const char* reason, void* self) noexcept;
    static int on_xrun(void* self) noexcept;
    Port register_port(const std::string& port_name, const char* type, unsigned long flags);
    void require_alive(const char* action) const;
    std::string describe() const;

    std::string server_;
    jack_client_t* client_ = nullptr;
    std::string name_;
    bool active_ = false;
    std::atomic<bool> alive_{true};
    std::atomic<std::size_t> xruns_{0};
    // The process thread's timing: written by it alone, read by any thread.
    ProcessHandler* handler_ = nullptr;
    double period_ns_per_frame_ = 0.0;
    /// One clock's sums, written by the process thread only, read by any.
    struct CallbackClock {
        std::atomic<std::uint64_t> over_period{0};
        std::atomic<std::uint64_t> busy_ns{0};
        std::atomic<std::uint64_t> longest_ns{0};
        void add(std::uint64_t took_ns, double period_ns) noexcept;
        CallbackTimes read(std::uint64_t calls) const noexcept;
    };
    std::atomic<std::uint64_t> calls_{0};
    std::atomic<std::uint64_t> blocked_{0};
    std::atomic<std::uint64_t> late_by_itself_{0};
    /// The latest late-by-itself callbacks, a ring indexed by their count.
    struct LateRecord {
        std::atomic<std::int64_t> began_ns{0};
        std::atomic<std::uint64_t> work_ns{0};
        std::atomic<std::uint64_t> wall_ns{0};
    };
    std::array<LateRecord, kLateKept> late_log_{};
    /// Where the last callback's period ended, to tell a skip by (process thread only).
    jack_nframes_t next_frame_ = 0;
    bool ran_ = false;
    std::atomic<std::uint64_t> skips_{0};
    std::atomic<std::uint64_t> frames_skipped_{0};
    /// The latest skips, a ring indexed by their count.
    struct SkipRecord {
        std::atomic<jack_nframes_t> from{0};
        std::atomic<jack_nframes_t> frames{0};
        std::atomic<std::int64_t> noticed_ns{0};
    };
    std::array<SkipRecord, kSkipsKept> skip_log_{};
    CallbackClock wall_;
    CallbackClock work_;
    static int on_process(jack_nframes_t frames, void* self) noexcept;
    /// Counts a skip when this period, beginning at `start`, is not where the last one ended.
    void note_skip(jack_nframes_t start, jack_nframes_t frames,
                   std::chrono::steady_clock::time_point began) noexcept;
    std::array<char, 256> shutdown_reason_{}; // written by on_shutdown before alive_ turns false
};

} // namespace duet::jack
