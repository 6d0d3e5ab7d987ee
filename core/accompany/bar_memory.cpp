#include "accompany/bar_memory.hpp"

#include <algorithm>

namespace duet::accompany {

namespace {

bool silent(const music::BarTokens& bar) noexcept {
    return std::all_of(bar.begin(), bar.end(), [](music::Token t) { return t == music::kRest; });
}

} // namespace

bool BarMemory::alike(const music::BarTokens& a, const music::BarTokens& b, int steps) noexcept {
    const int n = std::clamp(steps, 0, music::kStepsPerBar);
    int same = 0;
    for (std::size_t s = 0; s < static_cast<std::size_t>(n); ++s)
        same += a[s] == b[s] ? 1 : 0;
    return same >= n - (music::kStepsPerBar - kAlikeSteps) * n / music::kStepsPerBar;
}

void BarMemory::clear() noexcept {
    next_ = 0;
    count_ = 0;
}

void BarMemory::remember(const music::BarTokens& bar, bool opens_phrase,
                         std::optional<music::Chord> chord) noexcept {
    bars_[next_] = {bar, opens_phrase, chord};
    next_ = (next_ + 1) % capacity;
    count_ = std::min(count_ + 1, capacity);
}

const BarMemory::Entry& BarMemory::at(std::size_t age) const noexcept {
    return bars_[(next_ + capacity - 1 - age) % capacity];
}

std::optional<BarMemory::Recalled> BarMemory::recall(const music::BarTokens& last,
                                                     int heard) const noexcept {
    if (silent(last) || heard < kMinHeardSteps)
        return std::nullopt;
    // A candidate needs a successor in the same phrase: the newest bar has none yet.
    for (std::size_t age = 1; age < count_; ++age) {
        const Entry& candidate = at(age);
        const Entry& successor = at(age - 1);
        if (successor.opens_phrase || silent(candidate.tokens))
            continue;
        if (alike(candidate.tokens, last, heard))
            return Recalled{successor.tokens, successor.chord};
    }
    return std::nullopt;
}

} // namespace duet::accompany
