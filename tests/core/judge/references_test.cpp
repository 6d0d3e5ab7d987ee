// The HMM references on a bar worked by hand: a harmony model whose chords change only at the
// bar line, α = 0.7, and a bar of melody whose first half (E) three chords hold and whose second
// half (A) only one of them does.
#include "judge/references.hpp"

#include <gtest/gtest.h>

namespace duet::judge {
namespace {

using music::Chord;

HarmonyStatistics bar_line_changes() {
    HarmonyStatistics s;
    s.model.change_at.fill(0.0);
    s.model.change_at[0] = 1.0;
    for (std::size_t c = 0; c < s.model.after.size(); ++c)
        for (std::size_t d = 0; d < s.model.after.size(); ++d)
            s.model.after[c][d] = c == d ? 0.0 : 1.0 / 6.0;
    s.model.chord_tone_share = 0.7;
    return s;
}

/// One bar: E on its first eight sixteenths, A on the last eight.
std::vector<Frame> e_then_a() {
    std::vector<Frame> frames;
    for (int s = 0; s < music::kStepsPerBar; ++s) {
        Frame f;
        f.bar = 1;
        f.step = s;
        f.pitch_class = s < 8 ? 4 : 9;
        frames.push_back(f);
    }
    return frames;
}

TEST(HmmReferences, TheFilterKnowsOnlyWhatItHasHeard) {
    // Before any note, every chord is as likely: C, the lowest index. E is held by C, Em and Am,
    // a tie that stays C; only after the first A (frame 8, heard by frame 9) is it Am alone.
    const FrameChords chords = forward_filter(e_then_a(), bar_line_changes());
    ASSERT_EQ(chords.size(), 16U);
    for (std::size_t i = 0; i < 16; ++i)
        EXPECT_EQ(chords[i], music::pitch_class_mask(i <= 8 ? Chord::C : Chord::Am)) << i;
}

TEST(HmmReferences, TheSmootherHearsTheWholePhrase) {
    // The chord cannot change within the bar, and only Am holds both E and A: Am throughout,
    // from the first sixteenth on.
    const FrameChords chords = forward_backward(e_then_a(), bar_line_changes());
    ASSERT_EQ(chords.size(), 16U);
    for (std::size_t i = 0; i < 16; ++i)
        EXPECT_EQ(chords[i], music::pitch_class_mask(Chord::Am)) << i;
    EXPECT_TRUE(sees_future(Reference::hmm_smoother));
    EXPECT_FALSE(sees_future(Reference::hmm));
}

TEST(HmmReferences, TheSmootherFollowsAChangeAtTheBarLine) {
    // Two bars, E C G (only C holds all three) then D B G B (only G): the chord changes at
    // the bar line, and each bar's chord is its own from its first sixteenth.
    std::vector<Frame> frames;
    const int first[16] = {4, 4, 4, 4, 4, 4, 4, 4, 0, 0, 0, 0, 7, 7, 7, 7};
    const int second[16] = {2, 2, 2, 2, 11, 11, 11, 11, 7, 7, 7, 7, 11, 11, 11, 11};
    for (int bar = 1; bar <= 2; ++bar)
        for (int s = 0; s < music::kStepsPerBar; ++s) {
            Frame f;
            f.bar = static_cast<std::size_t>(bar);
            f.step = s;
            f.pitch_class = (bar == 1 ? first : second)[s];
            frames.push_back(f);
        }
    const FrameChords chords = forward_backward(frames, bar_line_changes());
    for (std::size_t i = 0; i < 32; ++i)
        EXPECT_EQ(chords[i], music::pitch_class_mask(i < 16 ? Chord::C : Chord::G)) << i;
}

} // namespace
} // namespace duet::judge
