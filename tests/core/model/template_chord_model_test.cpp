#include "model/template_chord_model.hpp"

#include <numeric>

#include <gtest/gtest.h>

namespace duet::model {
namespace {

using music::Chord;

constexpr music::Token kNoteC = 1, kNoteE = 5, kNoteG = 8;

// Bar C C C C E E E E G G G G - - - -: C appears in C, F, Am; E in C, Em, Am; G in C, Em, G.
// Scores: C 4+4+4 = 12, Dm 0, Em 4+4 = 8, F 4, G 4, Am 4+4 = 8, Bdim 0; total 36.
// P = 12/36, 0, 8/36, 4/36, 4/36, 8/36, 0.
TEST(TemplateChordModel, ProbabilitiesAreNormalisedScores) {
    const music::BarTokens bar = {kNoteC, kNoteC, kNoteC, kNoteC, kNoteE, kNoteE, kNoteE, kNoteE,
                                  kNoteG, kNoteG, kNoteG, kNoteG, 0,      0,      0,      0};
    TemplateChordModel model;
    const ChordProbabilities p = model.predict(bar, std::nullopt);
    const ChordProbabilities expected = {12.0F / 36, 0.0F,      8.0F / 36, 4.0F / 36,
                                         4.0F / 36,  8.0F / 36, 0.0F};
    for (std::size_t c = 0; c < p.size(); ++c)
        EXPECT_FLOAT_EQ(p[c], expected[c]) << c;
    EXPECT_EQ(model.chord(), Chord::C);
    EXPECT_FLOAT_EQ(std::accumulate(p.begin(), p.end(), 0.0F), 1.0F);
}

// After the first four tokens (C C C C) only C, F and Am score, 4 each: 1/3 each.
TEST(TemplateChordModel, PartialBarUsesThePushedStepsOnly) {
    TemplateChordModel model;
    model.reset(std::nullopt);
    for (int i = 0; i < 4; ++i)
        ASSERT_TRUE(model.push(kNoteC));
    const ChordProbabilities p = model.probabilities();
    EXPECT_EQ(model.steps(), 4);
    EXPECT_FLOAT_EQ(p[music::index(Chord::C)], 1.0F / 3);
    EXPECT_FLOAT_EQ(p[music::index(Chord::F)], 1.0F / 3);
    EXPECT_FLOAT_EQ(p[music::index(Chord::Am)], 1.0F / 3);
    EXPECT_FLOAT_EQ(p[music::index(Chord::G)], 0.0F);
}

// Only E: C, Em and Am tie at 1/3; the tie goes to the previous chord when it is one of them,
// else to C (first in the preference order C, G, F, Am, Dm, Em, Bdim).
TEST(TemplateChordModel, TiesFollowTheTemplateRules) {
    music::BarTokens bar{};
    bar.fill(kNoteE);
    TemplateChordModel model;
    model.predict(bar, Chord::Am);
    EXPECT_EQ(model.chord(), Chord::Am);
    model.predict(bar, Chord::G);
    EXPECT_EQ(model.chord(), Chord::C);
    model.predict(bar, std::nullopt);
    EXPECT_EQ(model.chord(), Chord::C);
}

TEST(TemplateChordModel, SilenceKeepsThePreviousChord) {
    TemplateChordModel model;
    ChordProbabilities p = model.predict({}, Chord::Dm);
    EXPECT_EQ(p, (ChordProbabilities{0, 1, 0, 0, 0, 0, 0}));
    EXPECT_EQ(model.chord(), Chord::Dm);
    p = model.predict({}, std::nullopt);
    EXPECT_EQ(p, (ChordProbabilities{1, 0, 0, 0, 0, 0, 0}));
    // A value outside the enumeration counts as no previous chord.
    p = model.predict({}, static_cast<Chord>(42));
    EXPECT_EQ(p, (ChordProbabilities{1, 0, 0, 0, 0, 0, 0}));
}

TEST(TemplateChordModel, PushRejectsBadTokensAndAFullBar) {
    TemplateChordModel model;
    model.reset(std::nullopt);
    EXPECT_FALSE(model.push(13));
    EXPECT_EQ(model.steps(), 0);
    for (int i = 0; i < music::kStepsPerBar; ++i)
        EXPECT_TRUE(model.push(kNoteG));
    EXPECT_FALSE(model.push(kNoteG));
    EXPECT_EQ(model.steps(), music::kStepsPerBar);
}

TEST(MostLikely, PicksTheLowestIndexAmongEqualMaxima) {
    EXPECT_EQ(most_likely({0.1F, 0.3F, 0.3F, 0.1F, 0.1F, 0.05F, 0.05F}), Chord::Dm);
    EXPECT_EQ(most_likely({0, 0, 0, 0, 0, 0, 1}), Chord::Bdim);
}

} // namespace
} // namespace duet::model
