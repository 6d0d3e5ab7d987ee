#include "support/jack_server.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

// libjack keeps its metadata in a Berkeley DB under /dev/shm/jack_db-<uid>, one for all servers
// of a user, and every jackd removes it when it exits. With private servers coming and going in
// parallel tests, a client may open while another test's server is removing it; libjack then
// reports "Cannot open DB environment", carries on without metadata, and libdb leaks the half-made
// environment. That leak is inside libdb, so LeakSanitizer is told to pass over libdb's
// allocations in every test that runs a JackServer (this file is linked into each of them).
extern "C" [[gnu::used]] const char* __lsan_default_suppressions() {
    return "leak:libdb-\n";
}

namespace duet::test {
namespace {

using namespace std::chrono_literals;

constexpr auto poll_interval = 10ms;
constexpr auto stop_grace = 5s;

// JACK 2 registers every server of a machine in one table of 8 (/dev/shm/jack-shm-registry). A
// server killed without unregistering (SIGKILL, a crash) keeps its row, and JACK gives a row back
// only to a new server of the same name: under ever-new names, dead servers would fill the table
// and then every jackd fails ("Failed to open server"). So the tests' servers take their names
// from a few slots, each held by an exclusive lock on a file while its server lives; a slot a dead
// process held is free again (the kernel drops its lock), and its next server reclaims the row.
constexpr int server_slots = 6; // of JACK's 8, leaving room for a user's own servers
constexpr auto slot_wait = 300s;

// Takes the first free slot: its server name, and the locked file's descriptor (-1 when the
// name was chosen by the test). Waits, bounded, while every slot is taken.
std::pair<std::string, int> take_server_slot() {
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    const auto deadline = std::chrono::steady_clock::now() + slot_wait;
    for (;;) {
        for (int slot = 0; slot < server_slots; ++slot) {
            const std::string name = "duet-test-slot-" + std::to_string(slot);
            const std::filesystem::path lock =
                dir / (name + "-" + std::to_string(getuid()) + ".lock");
            const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
            if (fd < 0)
                throw std::system_error(errno, std::generic_category(),
                                        "JackServer: open " + lock.string());
            if (flock(fd, LOCK_EX | LOCK_NB) == 0)
                return {name, fd};
            close(fd);
        }
        if (std::chrono::steady_clock::now() >= deadline)
            throw std::runtime_error("JackServer: all " + std::to_string(server_slots) +
                                     " test server slots stayed taken for " +
                                     std::to_string(slot_wait.count()) +
                                     " s (JACK registers 8 servers at most)");
        std::this_thread::sleep_for(100ms);
    }
}

// "<pid>-<counter>": unique among the clients of all processes running at one time.
std::string unique_tag() {
    static std::atomic<unsigned> counter{0};
    return std::to_string(getpid()) + "-" + std::to_string(counter++);
}

// The executable `program` on $PATH; throws naming it when there is none.
std::string find_program(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
        if (access(candidate.c_str(), X_OK) == 0)
            return candidate;
    }
    throw std::runtime_error("JackServer: '" + program +
                             "' is not on PATH (it comes with Debian's jackd2 package)");
}

// This process's environment for jackd: no audio device reservation, no D-Bus.
std::vector<std::string> server_environment() {
    std::vector<std::string> env;
    for (char** entry = environ; *entry != nullptr; ++entry) {
        const std::string_view variable(*entry);
        if (!variable.starts_with("JACK_NO_AUDIO_RESERVATION=") &&
            !variable.starts_with("DBUS_SESSION_BUS_ADDRESS=") &&
            !variable.starts_with("DBUS_SYSTEM_BUS_ADDRESS="))
            env.emplace_back(variable);
    }
    env.emplace_back("JACK_NO_AUDIO_RESERVATION=1");
    env.emplace_back("DBUS_SESSION_BUS_ADDRESS=disabled:");
    return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
    std::vector<char*> result;
    for (std::string& s : strings)
        result.push_back(s.data());
    result.push_back(nullptr);
    return result;
}

// An open file descriptor, closed when it goes out of scope.
struct Descriptor {
    Descriptor(int descriptor, const std::string& what) : fd(descriptor) {
        if (fd < 0)
            throw std::system_error(errno, std::generic_category(), "JackServer: cannot " + what);
    }
    ~Descriptor() { close(fd); }
    Descriptor(const Descriptor&) = delete;
    Descriptor& operator=(const Descriptor&) = delete;
    const int fd;
};

// Starts `program` with `args` (argv[0] included) and `env`, its stdout and stderr going to
// `output_fd` and stdin reading /dev/null. With `die_with_parent` the child gets SIGTERM when the
// calling thread dies. Everything the child needs is prepared here, so between fork and exec it
// makes only async-signal-safe calls.
pid_t spawn(const std::string& program, std::vector<std::string> args, std::vector<std::string> env,
            int output_fd, bool die_with_parent) {
    std::vector<char*> argv = pointers(args);
    std::vector<char*> envp = pointers(env);
    const Descriptor input(open("/dev/null", O_RDONLY | O_CLOEXEC), "open /dev/null");
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid == 0) {
        if (die_with_parent && (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent))
            _exit(126);
        if (dup2(input.fd, STDIN_FILENO) < 0 || dup2(output_fd, STDOUT_FILENO) < 0 ||
            dup2(output_fd, STDERR_FILENO) < 0)
            _exit(126);
        execve(program.c_str(), argv.data(), envp.data());
        constexpr char message[] = "JackServer: exec failed\n";
        [[maybe_unused]] const auto written = write(STDERR_FILENO, message, sizeof message - 1);
        _exit(127);
    }
    if (pid < 0)
        throw std::system_error(errno, std::generic_category(),
                                "JackServer: cannot fork for " + program);
    return pid;
}

// How a child ended, in words.
std::string describe_exit(int status) {
    if (WIFEXITED(status))
        return "exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status))
        return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
    return "stopped";
}

// Non-blocking reap: the child's wait status once it has ended.
bool reaped(pid_t pid, int& status) {
    pid_t result;
    do
        result = waitpid(pid, &status, WNOHANG);
    while (result < 0 && errno == EINTR);
    return result == pid;
}

void reap_blocking(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
}

void kill_and_reap(pid_t pid) {
    kill(pid, SIGKILL);
    reap_blocking(pid);
}

} // namespace

JackServer::JackServer() : JackServer(Options{}) {}

JackServer::JackServer(Options options) : options_(std::move(options)) {
    tag_ = unique_tag();
    if (options_.name.empty()) {
        std::tie(name_, slot_fd_) = take_server_slot();
        remove_leftover_shared_memory(); // of a server that died under this name
    } else {
        name_ = options_.name;
    }
    log_path_ = std::filesystem::temp_directory_path() / ("duet-jackd-" + tag_ + ".log");
    const std::string jackd = find_program("jackd");
    const std::string jack_wait = find_program("jack_wait");
    const std::vector<std::string> env = server_environment();

    const Descriptor log_file(
        open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644),
        "create " + log_path_.string());
    const Descriptor quiet(open("/dev/null", O_WRONLY | O_CLOEXEC), "open /dev/null");
    pid_ = spawn(jackd,
                 {jackd, "-n", name_, "-d", "dummy", "-r", std::to_string(options_.sample_rate),
                  "-p", std::to_string(options_.period)},
                 env, log_file.fd, true);
    running_ = true;
    try {
        const pid_t waiter = spawn(jack_wait,
                                   {jack_wait, "-w", "-s", name_, "-n", client_name("wait"), "-t",
                                    std::to_string(options_.startup_timeout_s)},
                                   env, quiet.fd, true);
        wait_until_answering(waiter);
    } catch (...) {
        stop();
        std::error_code ignored;
        std::filesystem::remove(log_path_, ignored);
        release_slot();
        throw;
    }
}

void JackServer::release_slot() noexcept {
    if (slot_fd_ >= 0)
        close(slot_fd_); // drops the lock: the slot's name is free for the next server
    slot_fd_ = -1;
}

void JackServer::wait_until_answering(pid_t waiter) {
    // Whichever ends first decides: jack_wait reaching the server, giving up, or jackd exiting.
    for (;;) {
        int status = 0;
        if (reaped(pid_, status)) {
            running_ = false;
            kill_and_reap(waiter);
            throw std::runtime_error("JackServer: jackd for server '" + name_ + "' " +
                                     describe_exit(status) + " before it answered; its output:\n" +
                                     log());
        }
        if (reaped(waiter, status)) {
            if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
                return;
            throw std::runtime_error("JackServer: server '" + name_ +
                                     "' did not answer jack_wait within " +
                                     std::to_string(options_.startup_timeout_s) + " s (jack_wait " +
                                     describe_exit(status) + "); jackd's output:\n" + log());
        }
        std::this_thread::sleep_for(poll_interval);
    }
}

JackServer::~JackServer() {
    stop();
    // A failing test, or one leaving by an exception (say from a fixture's constructor, before
    // GoogleTest records it), gets jackd's side of the story on stderr.
    if (::testing::Test::HasFailure() || std::uncaught_exceptions() > 0)
        std::cerr << "JackServer: what jackd said for server '" << name_ << "':\n" << log() << "\n";
    std::error_code ignored;
    std::filesystem::remove(log_path_, ignored);
    release_slot();
}

void JackServer::stop() noexcept {
    if (!running_)
        return;
    running_ = false;
    kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + stop_grace;
    int status = 0;
    while (!reaped(pid_, status)) {
        if (std::chrono::steady_clock::now() >= deadline) {
            kill_and_reap(pid_);
            break;
        }
        std::this_thread::sleep_for(poll_interval);
    }
    remove_leftover_shared_memory();
}

void JackServer::remove_leftover_shared_memory() const noexcept {
    // jackd removes its files when it stops cleanly, but a killed server leaves its own behind and
    // any server leaves those of clients still open when it went. JACK 2 on Linux keeps them in
    // /dev/shm as jack_<server>_* and jack_sem.<uid>_<server>_*; the '_' after the name keeps
    // server "x-1" from matching "x-10".
    const std::string server_prefix = "jack_" + name_ + "_";
    const std::string semaphore_prefix = "jack_sem." + std::to_string(getuid()) + "_" + name_ + "_";
    std::error_code error;
    std::vector<std::filesystem::path> leftovers;
    for (std::filesystem::directory_iterator it("/dev/shm", error), end; !error && it != end;
         it.increment(error)) {
        const std::string file = it->path().filename().string();
        if (file.starts_with(server_prefix) || file.starts_with(semaphore_prefix))
            leftovers.push_back(it->path());
    }
    for (const std::filesystem::path& leftover : leftovers)
        std::filesystem::remove(leftover, error);
}

std::string JackServer::log() const {
    std::ifstream in(log_path_);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

} // namespace duet::test
