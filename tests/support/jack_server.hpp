#pragma once

#include <filesystem>
#include <string>

#include <sys/types.h>

namespace duet::test {

/// A private JACK server for one test: `jackd -n <name> -d dummy -r <rate> -p <period>`, run as
/// a child process under a name no other running test uses: one of a few slots
/// ("duet-test-slot-N"), each held by a file lock while its server lives, so that a server that
/// died without unregistering leaves its row in JACK's 8-row server table to the next server of
/// its name instead of filling the table (jack_server.cpp). With every slot taken, the
/// constructor waits for one (at most 300 s).
///
/// The constructor returns once `jack_wait -w` reaches the server and throws std::runtime_error,
/// naming the server and quoting jackd's output, when it exits or does not answer in time. The
/// destructor stops it (SIGTERM, SIGKILL after a grace period) and reaps it, also when the test
/// fails or throws (printing jackd's output to stderr then); if the test process dies, the kernel
/// sends jackd SIGTERM (PR_SET_PDEATHSIG, which follows the thread that created the server, so
/// create it on a thread that outlives it). Stopping also removes the shared-memory files the
/// server or its clients left in /dev/shm. jackd runs with JACK_NO_AUDIO_RESERVATION=1 and D-Bus
/// disabled.
class JackServer {
public:
    struct Options {
        std::string name; ///< empty: a name unique to this process
        unsigned sample_rate = 48000;
        unsigned period = 256;           ///< frames per period
        unsigned startup_timeout_s = 20; ///< how long jack_wait may wait for the server
    };

    JackServer();
    explicit JackServer(Options options);
    ~JackServer();

    JackServer(const JackServer&) = delete;
    JackServer& operator=(const JackServer&) = delete;

    /// The server name clients pass to jack_client_open (JackServerName).
    const std::string& name() const { return name_; }
    /// A client name made from `base` that no other test process uses at the same time. Give
    /// every client on a test server one: JACK 2 names a client's socket after the client and
    /// the user only (/dev/shm/jack_<client>_<uid>_0), not the server, so clients of one name
    /// opening at the same moment on two servers trip over each other.
    std::string client_name(const std::string& base) const { return base + "-" + tag_; }
    /// jackd's process id; still valid after stop() for checking that it is gone.
    pid_t pid() const { return pid_; }
    unsigned sample_rate() const { return options_.sample_rate; }
    unsigned period() const { return options_.period; }

    /// Stops jackd now (what the destructor does); later calls do nothing.
    void stop() noexcept;

private:
    void wait_until_answering(pid_t waiter);
    void remove_leftover_shared_memory() const noexcept;
    void release_slot() noexcept;
    std::string log() const;

    Options options_;
    std::string tag_;
    std::string name_;
    std::filesystem::path log_path_;
    pid_t pid_ = -1;
    bool running_ = false;
    int slot_fd_ = -1; ///< the locked slot file while the server has its name; -1 none
};

} // namespace duet::test
