#include "bar_tokens.hpp"
#include "music/tokenizer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet::music {
namespace {

// Most cases use 60 BPM so the arithmetic is easy: a step is 60 / 60 / 4 = 0.25 s and the bar
// starting at 2 s has boundaries b_k = 2 + 0.25 k, so b_4 = 3, b_8 = 4, b_12 = 5, b_16 = 6.
constexpr BarGrid kGrid{2.0, 60.0, 0.03};
constexpr BarGrid kExactGrid{2.0, 60.0, 0.0};

// Tokens: C 1, C# 2, D 3, E 5, F 6, G 8, A 10, B 12.
midi::Note note(int pitch, double on, double off) {
    return midi::Note{static_cast<std::uint8_t>(pitch), 100, on, off, 0};
}

using namespace test; // tokens()

TEST(Tokenizer, EmptyBarIsAllRests) {
    EXPECT_EQ(tokenize_bar({}, kGrid), BarTokens{});
}

TEST(Tokenizer, WholeBarNoteHoldsEveryStep) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 6.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}));
}

// C D E F crotchets: 4 steps each.
TEST(Tokenizer, QuarterNotesRepeatTheirTokens) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 3.0), note(62, 3.0, 4.0),
                                           note(64, 4.0, 5.0), note(65, 5.0, 6.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({1, 1, 1, 1, 3, 3, 3, 3, 5, 5, 5, 5, 6, 6, 6, 6}));
}

// C on steps 0-1 (2.0..2.5), silence on 2-3, E on step 4 (3.0..3.25), silence to the bar line.
TEST(Tokenizer, SilentStepsAreRests) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 2.5), note(64, 3.0, 3.25)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({1, 1, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// The bar's notes may come in any order and need not be sorted.
TEST(Tokenizer, NoteOrderDoesNotMatter) {
    std::vector<midi::Note> notes = {note(65, 5.0, 6.0), note(60, 2.0, 3.0), note(64, 4.0, 5.0),
                                     note(62, 3.0, 4.0), note(67, 2.0, 3.0)};
    const BarTokens forward = tokenize_bar(notes, kGrid);
    std::reverse(notes.begin(), notes.end());
    EXPECT_EQ(tokenize_bar(notes, kGrid), forward);
    // C and G tie on steps 0-3; G is higher.
    EXPECT_EQ(forward, tokens({8, 8, 8, 8, 3, 3, 3, 3, 5, 5, 5, 5, 6, 6, 6, 6}));
}

// G held from the previous bar (0.5 s) to 2.75 s sounds in steps 0-2 (2.0..2.75) only; A from
// 5.5 s over the next bar line (to 8 s) sounds in steps 14-15 (5.5..6.0) only.
TEST(Tokenizer, NotesOverTheBarLineCountInsideOnly) {
    const std::vector<midi::Note> notes = {note(67, 0.5, 2.75), note(69, 5.5, 8.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid),
              tokens({8, 8, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 10, 10}));
}

// A note from before the bar to after it (1 s .. 7 s) holds every step.
TEST(Tokenizer, NoteSpanningTheWholeBarAndMore) {
    const std::vector<midi::Note> notes = {note(71, 1.0, 7.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid),
              tokens({12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12}));
}

// Entirely before (0..1.9), ending exactly on beat 1 (1..2), starting exactly on the next bar
// line (6..7), entirely after (6.1..7): none sounds in [2, 6).
TEST(Tokenizer, NotesOutsideTheBarAreIgnored) {
    const std::vector<midi::Note> notes = {note(60, 0.0, 1.9), note(62, 1.0, 2.0),
                                           note(64, 6.0, 7.0), note(65, 6.1, 7.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), BarTokens{});
    EXPECT_EQ(tokenize_bar(notes, kExactGrid), BarTokens{});
}

// Step 0 is 2.0..2.25. C sounds 2.0..2.1 (0.10 s), E 2.1..2.25 (0.15 s) and on to 2.5: E wins
// step 0 and holds step 1. No time is within 0.03 s of a boundary except the ones on it.
TEST(Tokenizer, LongestHeldWithinTheStepWins) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 2.1), note(64, 2.1, 2.5)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({5, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
    // The other way round: C 2.0..2.15 (0.15 s) beats E 2.15..2.25 (0.10 s).
    const std::vector<midi::Note> later = {note(60, 2.0, 2.15), note(64, 2.15, 2.5)};
    EXPECT_EQ(tokenize_bar(later, kGrid), tokens({1, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// A chord in the melody: C4 E4 G4 struck together on beat 1. While all three sound (2.0..2.5)
// they tie and the highest, G4, wins. G4 is let go at 2.5; then C4 and E4 tie to 3.0 and E4 wins.
TEST(Tokenizer, SimultaneousNotesTieToTheHigherPitch) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 3.0), note(64, 2.0, 3.0),
                                           note(67, 2.0, 2.5)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({8, 8, 5, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// The tie goes to the higher MIDI pitch, not the higher pitch class: G4 (67, token 8) against
// C5 (72, token 1) -> C5's token 1.
TEST(Tokenizer, TieIsByMidiPitchNotPitchClass) {
    const std::vector<midi::Note> notes = {note(67, 2.0, 3.0), note(72, 2.0, 3.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// Rolled chord, each note struck 10 ms after the one before (2.00, 2.01, 2.02; all within the
// tolerance of b_0, so all start at 2.0): B3 D4 G4 tie again, and the top note G4 wins.
TEST(Tokenizer, SlightlyRolledChordStillTies) {
    const std::vector<midi::Note> notes = {note(59, 2.0, 3.0), note(62, 2.01, 3.0),
                                           note(67, 2.02, 3.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({8, 8, 8, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// Octave jump: C4 on steps 0-1, C5 on steps 2-3. Both are token 1, exactly what a C held over
// steps 0-3 gives: a new onset of the same pitch class is indistinguishable from a hold.
TEST(Tokenizer, OctaveJumpGivesTheSameTokenAsAHold) {
    const std::vector<midi::Note> jump = {note(60, 2.0, 2.5), note(72, 2.5, 3.0)};
    const std::vector<midi::Note> held = {note(60, 2.0, 3.0)};
    const BarTokens expected = tokens({1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    EXPECT_EQ(tokenize_bar(jump, kGrid), expected);
    EXPECT_EQ(tokenize_bar(held, kGrid), expected);
}

// Legato C then D, C let go 10 ms before the D is struck 10 ms late (2.99 and 3.01 around b_4 = 3):
// both snap to 3.0, so C holds steps 0-3 and D steps 4-7, with no rest between them. Without the
// tolerance each step is still claimed by the note that sounds most of it: no rest either.
TEST(Tokenizer, LegatoReleaseAHairEarlyLeavesNoRest) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 2.99), note(62, 3.01, 4.0)};
    const BarTokens expected = tokens({1, 1, 1, 1, 3, 3, 3, 3, 0, 0, 0, 0, 0, 0, 0, 0});
    EXPECT_EQ(tokenize_bar(notes, kGrid), expected);
    EXPECT_EQ(tokenize_bar(notes, kExactGrid), expected);
}

// Legato line around a step boundary: E released at 2.73 (0.02 before b_3 = 2.75, so it snaps to
// 2.75) and F struck at 2.77 (0.02 after, snaps to 2.75): steps 0-2 E, step 3 F.
TEST(Tokenizer, LegatoAroundAStepBoundarySnapsBothEnds) {
    const std::vector<midi::Note> notes = {note(64, 2.0, 2.73), note(65, 2.77, 3.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({5, 5, 5, 6, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// C released 20 ms late (2.52, b_2 = 2.5) before a rest: with the tolerance step 2 is a rest;
// without it step 2 has C sounding 0.02 s and nothing else, so it takes C's token.
TEST(Tokenizer, LateReleaseDoesNotSpillIntoTheNextStep) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 2.52)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(tokenize_bar(notes, kExactGrid),
              tokens({1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// D struck 20 ms early (2.98 for b_4 = 3.0) after a rest: it starts on step 4, step 3 stays a
// rest. Without the tolerance step 3 would take D.
TEST(Tokenizer, EarlyOnsetDoesNotClaimThePreviousStep) {
    const std::vector<midi::Note> notes = {note(62, 2.98, 3.5)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({0, 0, 0, 0, 3, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(tokenize_bar(notes, kExactGrid),
              tokens({0, 0, 0, 3, 3, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// Just outside the tolerance nothing snaps: C released 0.04 s after b_2 (2.54) keeps step 2.
TEST(Tokenizer, TimesBeyondTheToleranceDoNotSnap) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 2.54)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// Grace note G 2.98..3.02 into the main note E 3.02..4.0. Both ends of the grace note are within
// 0.03 s of b_4 = 3.0, so it shrinks to nothing; E starts on 3.0. Steps 3 and 4: rest and E.
// Without the tolerance the grace note would own step 3 (the only sound there).
TEST(Tokenizer, GraceNoteAcrossABoundaryVanishes) {
    const std::vector<midi::Note> notes = {note(67, 2.98, 3.02), note(64, 3.02, 4.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({0, 0, 0, 0, 5, 5, 5, 5, 0, 0, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(tokenize_bar(notes, kExactGrid),
              tokens({0, 0, 0, 8, 5, 5, 5, 5, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// Grace note D on the beat 3.0..3.06 (0.06 s, longer than the tolerance), main note E 3.06..4.0:
// in step 4 (3.0..3.25) D sounds 0.06 s and E 0.19 s, so E wins.
TEST(Tokenizer, GraceNoteDoesNotBeatTheNoteThatFillsTheStep) {
    const std::vector<midi::Note> notes = {note(62, 3.0, 3.06), note(64, 3.06, 4.0)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), tokens({0, 0, 0, 0, 5, 5, 5, 5, 0, 0, 0, 0, 0, 0, 0, 0}));
}

// Across the bar lines: a note of the previous bar let go 20 ms late (1.0..2.02) does not sound
// in step 0; a note struck 20 ms before beat 1 (1.98..2.5) belongs to this bar from step 0; a
// note struck 20 ms before the next bar line (5.98..7) belongs to the next bar, not to step 15.
TEST(Tokenizer, ToleranceAtTheBarLines) {
    const std::vector<midi::Note> late_release = {note(69, 1.0, 2.02)};
    EXPECT_EQ(tokenize_bar(late_release, kGrid), BarTokens{});
    EXPECT_EQ(tokenize_bar(late_release, kExactGrid),
              tokens({10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));

    const std::vector<midi::Note> early_downbeat = {note(60, 1.98, 2.5)};
    EXPECT_EQ(tokenize_bar(early_downbeat, kGrid),
              tokens({1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));

    const std::vector<midi::Note> early_next_bar = {note(64, 5.98, 7.0)};
    EXPECT_EQ(tokenize_bar(early_next_bar, kGrid), BarTokens{});
    EXPECT_EQ(tokenize_bar(early_next_bar, kExactGrid),
              tokens({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 5}));
}

// A note shorter than the tolerance that would sound in a step alone: with 0.03 s, a blip at
// 4.51..4.52 (b_10 = 4.5) snaps to nothing; one at 4.6..4.62 (0.1 s from b_10, 0.13 s from b_11)
// does not snap and owns step 10.
TEST(Tokenizer, ShortNotesNearAndFarFromBoundaries) {
    const std::vector<midi::Note> near = {note(60, 4.51, 4.52)};
    EXPECT_EQ(tokenize_bar(near, kGrid), BarTokens{});
    const std::vector<midi::Note> far = {note(60, 4.6, 4.62)};
    EXPECT_EQ(tokenize_bar(far, kGrid), tokens({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}));
}

TEST(Tokenizer, ZeroLengthNoteIsSilent) {
    const std::vector<midi::Note> notes = {note(60, 3.1, 3.1)};
    EXPECT_EQ(tokenize_bar(notes, kGrid), BarTokens{});
}

// The default grid: 90 BPM, a step of 60 / 90 / 4 = 1/6 s, a bar of 8/3 s. Bar 2 of a take that
// starts at 0 begins at 8/3. Eighth notes are 1/3 s: A B C5 D5 on 8/3 + {0, 1/3, 2/3, 1}, each
// held 1/3 s, then a half note E5 from 8/3 + 4/3 = 4 s to the bar line 16/3: steps 0-1 A, 2-3 B,
// 4-5 C, 6-7 D, 8-15 E.
TEST(Tokenizer, DefaultGridIsNinetyBpm) {
    BarGrid grid;
    grid.start = 8.0 / 3.0;
    EXPECT_DOUBLE_EQ(grid.step_duration(), 1.0 / 6.0);
    EXPECT_DOUBLE_EQ(grid.duration(), 8.0 / 3.0);
    const double s = grid.start;
    const double e = 1.0 / 3.0;
    const std::vector<midi::Note> notes = {note(69, s, s + e), note(71, s + e, s + 2 * e),
                                           note(72, s + 2 * e, s + 3 * e),
                                           note(74, s + 3 * e, s + 4 * e), note(76, 4.0, 16.0 / 3)};
    EXPECT_EQ(tokenize_bar(notes, grid),
              tokens({10, 10, 12, 12, 1, 1, 3, 3, 5, 5, 5, 5, 5, 5, 5, 5}));
}

TEST(Tokenizer, BadGridThrows) {
    const std::vector<midi::Note> notes = {note(60, 2.0, 3.0)};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(tokenize_bar(notes, BarGrid{2.0, 0.0, 0.03}), std::invalid_argument);
    EXPECT_THROW(tokenize_bar(notes, BarGrid{2.0, -90.0, 0.03}), std::invalid_argument);
    EXPECT_THROW(tokenize_bar(notes, BarGrid{2.0, nan, 0.03}), std::invalid_argument);
    EXPECT_THROW(tokenize_bar(notes, BarGrid{nan, 60.0, 0.03}), std::invalid_argument);
    EXPECT_THROW(tokenize_bar(notes, BarGrid{2.0, 60.0, -0.01}), std::invalid_argument);
    // Half a step at 60 BPM is 0.125 s: a tolerance that large would let boundaries overlap.
    EXPECT_THROW(tokenize_bar(notes, BarGrid{2.0, 60.0, 0.125}), std::invalid_argument);
    EXPECT_NO_THROW(tokenize_bar(notes, BarGrid{2.0, 60.0, 0.124}));
}

TEST(Tokenizer, BadNoteThrowsNamingIt) {
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<midi::Note> backwards = {note(60, 2.0, 3.0), note(62, 3.0, 2.5)};
    try {
        tokenize_bar(backwards, kGrid);
        FAIL() << "a note released before its onset was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("note 1"), std::string::npos) << e.what();
    }
    const std::vector<midi::Note> endless = {note(60, 2.0, inf)};
    EXPECT_THROW(tokenize_bar(endless, kGrid), std::invalid_argument);
    const std::vector<midi::Note> too_high = {note(200, 2.0, 3.0)};
    EXPECT_THROW(tokenize_bar(too_high, kGrid), std::invalid_argument);
}

} // namespace
} // namespace duet::music
