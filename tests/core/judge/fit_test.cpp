// The judge's scorer on frames worked by hand.
#include "judge/fit.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace duet::judge {
namespace {

using music::Chord;

Frame frame(std::size_t bar, int step, int pitch_class, int next = -1,
            std::optional<Chord> label = std::nullopt) {
    Frame f;
    f.bar = bar;
    f.step = step;
    f.time = double(bar) + step / 16.0;
    f.pitch_class = pitch_class;
    f.next_pitch_class = next;
    f.label = label;
    return f;
}

midi::Note note(int pitch, double on, double off) {
    midi::Note n;
    n.pitch = static_cast<std::uint8_t>(pitch);
    n.on = on;
    n.off = off;
    return n;
}

TEST(SoundingChords, IsThePitchClassSetOfTheNotesSoundingThen) {
    const std::vector<midi::Note> notes = {note(48, 1.0, 2.0), note(52, 1.0, 2.0),
                                           note(55, 1.0, 3.0), note(57, 2.5, 3.0)};
    const SoundingChords s(notes);
    EXPECT_EQ(s.at(0.5), 0u);
    EXPECT_EQ(s.at(1.0), mask_of(Chord::C));
    EXPECT_EQ(s.at(1.99), mask_of(Chord::C));
    EXPECT_EQ(s.at(2.2), 1u << 7);
    EXPECT_EQ(s.at(2.7), (1u << 7) | (1u << 9));
    EXPECT_EQ(s.at(3.0), 0u);
}

TEST(Score, CountsChordTonesPassingTonesConsonanceAndChanges) {
    // Bar 1 under C: E (tone), F resolving to E (passing: a semitone to a chord tone), D going to
    // A (not passing: A is no tone of C), a rest. Bar 2 under G: G (tone, labelled G), then
    // under Am: A (tone, labelled G: not strict).
    const std::vector<Frame> frames = {frame(1, 0, 4, -1, Chord::C), frame(1, 1, 5, 4, Chord::C),
                                       frame(1, 2, 2, 9, Chord::C),  frame(1, 3, -1),
                                       frame(2, 0, 7, 9, Chord::G),  frame(2, 1, 9, -1, Chord::G)};
    const FrameChords chords = {mask_of(Chord::C), mask_of(Chord::C), mask_of(Chord::C),
                                mask_of(Chord::C), mask_of(Chord::G), mask_of(Chord::Am)};
    FitTally t;
    score(frames, chords, t);
    EXPECT_EQ(t.melody, 5u);
    EXPECT_EQ(t.chord_tone, 3u);
    EXPECT_EQ(t.passing, 1u);
    EXPECT_EQ(t.labelled, 5u);
    EXPECT_EQ(t.strict, 4u); // E, F, D under C (labelled C), G under G; A under Am is labelled G
    EXPECT_EQ(t.bars, 2u);
    EXPECT_EQ(t.changes, 2u); // C -> G, G -> Am
    // PCS: E vs C E G: |4-0| 4 +1, 0 +1, |4-7| 3 +1 = 3; F vs C E G: 5 0, 1 -1, 2 -1 = -2;
    // D vs C E G: 2 -1, 2 -1, 5 0 = -2; G vs G B D: 0 +1, 4 +1, 5 0 = 2; A vs A C E: 0 +1, 9 +1,
    // 5 0 = 2. Sum 3, over 15 pairs.
    EXPECT_EQ(t.pairs, 15u);
    EXPECT_DOUBLE_EQ(t.consonance, 3.0);
    const Fit f = fit_of(t);
    EXPECT_DOUBLE_EQ(f.note_in_chord, 3.0 / 5.0);
    EXPECT_DOUBLE_EQ(f.ctnctr, 4.0 / 5.0);
    EXPECT_DOUBLE_EQ(f.strict, 4.0 / 5.0);
    EXPECT_DOUBLE_EQ(f.pcs, 0.2);
    EXPECT_DOUBLE_EQ(f.change_rate, 1.0);
    EXPECT_DOUBLE_EQ(f.coverage, 1.0);
    // Histogram: C 4 frames, G 1, Am 1: -Σ p ln p.
    const double expected = -(4.0 / 6 * std::log(4.0 / 6) + 2 * (1.0 / 6 * std::log(1.0 / 6)));
    EXPECT_NEAR(f.entropy, expected, 1e-12);
}

TEST(Score, SilenceIsUnaccompaniedAndANewPhraseIsNoChange) {
    const std::vector<Frame> frames = {frame(1, 0, 0), frame(1, 1, 0), frame(4, 0, 7)};
    const FrameChords chords = {0u, mask_of(Chord::C), mask_of(Chord::G)};
    FitTally t;
    score(frames, chords, t);
    EXPECT_EQ(t.unaccompanied, 1u);
    EXPECT_EQ(t.melody, 2u);
    EXPECT_EQ(t.changes, 0u); // bar 4 is not bar 1's successor
    EXPECT_EQ(t.bars, 2u);
    EXPECT_DOUBLE_EQ(fit_of(t).coverage, 2.0 / 3.0);
    EXPECT_THROW(score(frames, FrameChords{0u}, t), std::invalid_argument);
}

TEST(MeanFit, AveragesSongsNotFrames) {
    FitTally a, b;
    a.melody = 10;
    a.chord_tone = 10;
    b.melody = 30;
    b.chord_tone = 0;
    FitTally empty;
    const std::vector<FitTally> songs = {a, b, empty};
    EXPECT_DOUBLE_EQ(mean_fit(songs).note_in_chord, 0.5);
}

} // namespace
} // namespace duet::judge
