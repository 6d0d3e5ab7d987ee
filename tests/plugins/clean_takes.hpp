#pragma once
// How long a test under jalv plays a take again when it overlapped an xrun.
#include <chrono>

namespace duet::test {

/// Takes are compared frame for frame, which JACK keeps exact only in periods without xruns; a
/// take that overlapped one measures the machine's load (a CPU-bound test running beside it),
/// not the plugin, and is played again. For how long: at least one take, then more while the
/// budget lasts. The budget rides out the longest CPU-bound neighbour in the test run (the
/// POP909 report keeps a core busy about 90 s) and, with one take after it, stays inside the
/// test's 300 s timeout.
class CleanTakeBudget {
public:
    explicit CleanTakeBudget(std::chrono::seconds budget = std::chrono::seconds(150))
        : until_(std::chrono::steady_clock::now() + budget) {}
    /// Whether another take may be played after `played` that were not clean.
    bool another(int played) const {
        return played == 0 || std::chrono::steady_clock::now() < until_;
    }

private:
    std::chrono::steady_clock::time_point until_;
};

} // namespace duet::test
