#pragma once

#include "music/chord.hpp"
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
    /// A bar heard only in part (a decision made ahead) is recalled by its first steps, at least
    /// this many, alike in the same proportion (at most 2 × heard / 16 of them differing).
    static constexpr int kMinHeardSteps = 8;

    void clear() noexcept;
    /// A finished bar, in order; `opens_phrase`: it follows nothing (a phrase's first bar);
    /// `chord`: the chord struck on its downbeat, if one was.
    void remember(const music::BarTokens& bar, bool opens_phrase,
                  std::optional<music::Chord> chord = std::nullopt) noexcept;
    /// What a recall brings back: the bar that followed, and the chord remembered with it.
    struct Recalled {
        music::BarTokens tokens{};
        std::optional<music::Chord> chord;
    };
    /// The bar that followed, in the same phrase, the most recent remembered bar alike to `last`
    /// and not silent, with its chord, if any; with `heard` under 16, `last` is known only in its
    /// first `heard` steps, which must be alike (kMinHeardSteps or more).
    [[nodiscard]] std::optional<Recalled> recall(const music::BarTokens& last,
                                                 int heard = music::kStepsPerBar) const noexcept;
    [[nodiscard]] std::size_t size() const noexcept { return count_; }
    /// At least kAlikeSteps of the two bars' tokens are equal; of their first `steps` only, all
    /// but 2 × steps / 16 of them (rounded down).
    [[nodiscard]] static bool alike(const music::BarTokens& a, const music::BarTokens& b,
                                    int steps = music::kStepsPerBar) noexcept;

private:
    struct Entry {
        music::BarTokens tokens{};
        bool opens_phrase = true;
        std::optional<music::Chord> chord;
    };
    [[nodiscard]] const Entry& at(std::size_t age) const noexcept; ///< 0: the newest

    std::array<Entry, capacity> bars_{};
    std::size_t next_ = 0; ///< where the next bar goes
    std::size_t count_ = 0;
};

} // namespace duet::accompany
