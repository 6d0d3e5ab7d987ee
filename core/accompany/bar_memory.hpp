#pragma once

#include "music/token.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace duet::accompany {

/// The bars of melody heard so far, across phrases, to recognise a passage played before: songs
/// repeat their phrases, and what followed a bar the last time is the best guess of what follows
/// it now. A fixed ring of the last `capacity` bars (about eleven minutes at 90 BPM); nothing
/// allocates, locks or throws.
class BarMemory {
public:
    static constexpr std::size_t capacity = 256;
    /// Two bars are alike when at least this many of their 16 tokens are equal.
    static constexpr int kAlikeSteps = 14;

    void clear() noexcept;
    /// A finished bar, in order; `opens_phrase`: it follows nothing (a phrase's first bar).
    void remember(const music::BarTokens& bar, bool opens_phrase) noexcept;
    /// The bar that followed, in the same phrase, the most recent remembered bar alike to `last`
    /// and not silent, if any.
    [[nodiscard]] std::optional<music::BarTokens>
    recall_after(const music::BarTokens& last) const noexcept;
    [[nodiscard]] std::size_t size() const noexcept { return count_; }
    /// At least kAlikeSteps of the two bars' tokens are equal.
    [[nodiscard]] static bool alike(const music::BarTokens& a, const music::BarTokens& b) noexcept;

private:
    struct Entry {
        music::BarTokens tokens{};
        bool opens_phrase = true;
    };
    [[nodiscard]] const Entry& at(std::size_t age) const noexcept; ///< 0: the newest

    std::array<Entry, capacity> bars_{};
    std::size_t next_ = 0; ///< where the next bar goes
    std::size_t count_ = 0;
};

} // namespace duet::accompany
