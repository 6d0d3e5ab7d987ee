// duet_stall_probe: what the machine itself does to a real-time thread, for the soak to set beside
// Duet's late callbacks.
//
// One thread per online CPU, pinned to it, at the highest SCHED_FIFO priority (above JACK's
// threads, as cyclictest runs), wakes on an absolute CLOCK_MONOTONIC timer every millisecond and
// does nothing else: a few microseconds a millisecond, which no callback of Duet's can delay, since
// the probe preempts it. So a wake-up later than THRESHOLD_MS is the machine's: the CPU was held by
// the kernel (an interrupt, a section it cannot leave) or, on a virtual machine, not given by the
// hypervisor (a stalled virtual CPU), and whatever ran on that CPU then was charged the time. Each
// is printed as
//
//   stall: cpu N at T s, L ms late
//
// (T its intended time on CLOCK_MONOTONIC, the clock of std::chrono::steady_clock and of duet's
// "late:" lines), and on SIGINT or SIGTERM one line per CPU:
//
//   probe: cpu N: W wake-ups, S late, longest L ms
//
// Without the privilege for SCHED_FIFO the threads run at normal priority and the first line says
// so. Exits 2 on a usage error.
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

namespace {

std::atomic<bool> stop{false};
std::mutex output; // one line at a time

void on_signal(int) {
    stop.store(true);
}

constexpr long kIntervalNs = 1'000'000;

double seconds(const timespec& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

void add_ns(timespec& t, long ns) {
    t.tv_nsec += ns;
    while (t.tv_nsec >= 1'000'000'000L) {
        t.tv_nsec -= 1'000'000'000L;
        ++t.tv_sec;
    }
}

struct Tally {
    unsigned long wakeups = 0, late = 0;
    double longest = 0.0;
};

void probe(int cpu, double threshold, Tally& tally) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (!stop.load(std::memory_order_relaxed)) {
        add_ns(next, kIntervalNs);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR)
            if (stop.load())
                return;
        timespec now{};
        clock_gettime(CLOCK_MONOTONIC, &now);
        ++tally.wakeups;
        const double late = seconds(now) - seconds(next);
        if (late > tally.longest)
            tally.longest = late;
        if (late > threshold) {
            ++tally.late;
            const std::lock_guard<std::mutex> lock(output);
            std::printf("stall: cpu %d at %.6f s, %.3f ms late\n", cpu, seconds(next), late * 1e3);
            std::fflush(stdout);
            // Wake-ups missed in the stall are not made up: the next is a period from now.
            next = now;
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    char* end = nullptr;
    const double threshold_ms = argc == 2 ? std::strtod(argv[1], &end) : -1.0;
    if (argc != 2 || end == argv[1] || *end != '\0' || !(threshold_ms > 0.0)) {
        std::fprintf(stderr, "usage: %s THRESHOLD_MS\n", argv[0]);
        return 2;
    }
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);

    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    std::vector<Tally> tallies(static_cast<std::size_t>(cpus > 0 ? cpus : 1));
    std::vector<std::thread> threads;
    bool fifo = true;
    for (std::size_t cpu = 0; cpu < tallies.size(); ++cpu) {
        threads.emplace_back(probe, static_cast<int>(cpu), threshold_ms * 1e-3,
                             std::ref(tallies[cpu]));
        sched_param param{};
        param.sched_priority = sched_get_priority_max(SCHED_FIFO);
        if (pthread_setschedparam(threads.back().native_handle(), SCHED_FIFO, &param) != 0)
            fifo = false;
    }
    {
        const std::lock_guard<std::mutex> lock(output);
        std::printf("probe: %zu CPUs, every %.1f ms, %s, wake-ups over %.3f ms printed\n",
                    tallies.size(), kIntervalNs * 1e-6,
                    fifo ? "SCHED_FIFO at the highest priority"
                         : "normal priority (SCHED_FIFO refused)",
                    threshold_ms);
        std::fflush(stdout);
    }
    for (std::thread& t : threads)
        t.join();
    for (std::size_t cpu = 0; cpu < tallies.size(); ++cpu)
        std::printf("probe: cpu %zu: %lu wake-ups, %lu late, longest %.3f ms\n", cpu,
                    tallies[cpu].wakeups, tallies[cpu].late, tallies[cpu].longest * 1e3);
    return 0;
}
