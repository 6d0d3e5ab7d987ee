// The accompanist's memory of the bars played, on bars written out by hand.
#include "accompany/bar_memory.hpp"

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

music::BarTokens quarters(int a, int b, int c, int d) {
    music::BarTokens bar{};
    const int notes[] = {a, b, c, d};
    for (int beat = 0; beat < 4; ++beat)
        for (int s = 0; s < 4; ++s)
            bar[static_cast<std::size_t>(4 * beat + s)] = static_cast<music::Token>(notes[beat]);
    return bar;
}

// Ode to Joy's first phrase in tokens (pitch class + 1): E E F G | G F E D | C C D E.
const music::BarTokens kBar1 = quarters(5, 5, 6, 8);
const music::BarTokens kBar2 = quarters(8, 6, 5, 3);
const music::BarTokens kBar3 = quarters(1, 1, 3, 5);

/// What the memory recalls after `last` (heard in its first `heard` steps): the bar, the chord.
std::optional<music::BarTokens> bar_after(const BarMemory& memory, const music::BarTokens& last,
                                          int heard = music::kStepsPerBar) {
    const auto r = memory.recall(last, heard);
    return r ? std::optional(r->tokens) : std::nullopt;
}
std::optional<music::Chord> chord_after(const BarMemory& memory, const music::BarTokens& last,
                                        int heard = music::kStepsPerBar) {
    const auto r = memory.recall(last, heard);
    return r ? r->chord : std::nullopt;
}

TEST(BarMemory, RecallsWhatFollowedTheLatestAlikeBar) {
    BarMemory memory;
    memory.remember(kBar1, true);
    memory.remember(kBar2, false);
    memory.remember(kBar3, false);
    ASSERT_EQ(bar_after(memory, kBar1), kBar2);
    EXPECT_EQ(bar_after(memory, kBar2), kBar3);
    EXPECT_FALSE(bar_after(memory, kBar3)); // nothing followed it yet
    // Alike: two sixteenths of sixteen may differ, three may not.
    music::BarTokens varied = kBar1;
    varied[3] = varied[7] = 12;
    EXPECT_EQ(bar_after(memory, varied), kBar2);
    varied[11] = 12;
    EXPECT_FALSE(bar_after(memory, varied));
    // The latest wins: after E E F G came C C D E the second time.
    memory.remember(kBar1, false);
    memory.remember(kBar3, false);
    EXPECT_EQ(bar_after(memory, kBar1), kBar3);
}

TEST(BarMemory, APhraseBreakIsNoSuccessionAndSilenceIsNoBar) {
    BarMemory memory;
    memory.remember(kBar1, true);
    memory.remember(kBar2, true); // a new phrase began: it did not follow bar 1
    memory.remember(kBar3, false);
    EXPECT_FALSE(bar_after(memory, kBar1));
    EXPECT_EQ(bar_after(memory, kBar2), kBar3);
    const music::BarTokens silent{};
    memory.remember(silent, false);
    memory.remember(kBar1, false);
    EXPECT_FALSE(bar_after(memory, silent));
}

TEST(BarMemory, RecallsTheChordRememberedWithTheBarThatFollowed) {
    BarMemory memory;
    memory.remember(kBar1, true, music::Chord::C);
    memory.remember(kBar2, false, music::Chord::G);
    memory.remember(kBar3, false); // no chord fitted it
    EXPECT_EQ(chord_after(memory, kBar1), music::Chord::G);
    EXPECT_EQ(chord_after(memory, kBar2), std::nullopt);
    EXPECT_EQ(chord_after(memory, kBar3), std::nullopt); // nothing followed it yet
    // The latest wins, with its chord.
    memory.remember(kBar1, false, music::Chord::C);
    memory.remember(kBar2, false, music::Chord::Em);
    EXPECT_EQ(chord_after(memory, kBar1), music::Chord::Em);
}

TEST(BarMemory, ABarHeardInPartIsRecalledByWhatWasHeard) {
    // A decision made ahead knows only the first steps of the bar: E E F and the G not yet
    // played (held F). Alike over the twelve heard (at most one of them differing), it recalls
    // what followed E E F G; all sixteen read together (four differ) would not.
    BarMemory memory;
    memory.remember(kBar1, true);
    memory.remember(kBar2, false, music::Chord::G);
    music::BarTokens partial = quarters(5, 5, 6, 6);
    EXPECT_FALSE(bar_after(memory, partial));
    EXPECT_EQ(bar_after(memory, partial, 12), kBar2);
    EXPECT_EQ(chord_after(memory, partial, 12), music::Chord::G);
    partial[1] = 12;
    EXPECT_EQ(bar_after(memory, partial, 12), kBar2); // one of twelve may differ ...
    partial[5] = 12;
    EXPECT_FALSE(bar_after(memory, partial, 12)); // ... not two
    // Under half a bar heard says too little.
    EXPECT_FALSE(bar_after(memory, kBar1, BarMemory::kMinHeardSteps - 1));
    EXPECT_EQ(bar_after(memory, kBar1, BarMemory::kMinHeardSteps), kBar2);
}

TEST(BarMemory, KeepsTheLastBarsOnly) {
    BarMemory memory;
    memory.remember(kBar1, true);
    memory.remember(kBar2, false);
    for (std::size_t i = 0; i < BarMemory::capacity; ++i)
        memory.remember(kBar3, false);
    EXPECT_EQ(memory.size(), BarMemory::capacity);
    EXPECT_FALSE(bar_after(memory, kBar1)); // pushed out
    memory.clear();
    EXPECT_EQ(memory.size(), 0u);
    EXPECT_FALSE(bar_after(memory, kBar3));
}

} // namespace
} // namespace duet::accompany
