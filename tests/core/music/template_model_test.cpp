#include "bar_tokens.hpp"
#include "music/template_model.hpp"

#include <algorithm>
#include <stdexcept>

#include <gtest/gtest.h>

namespace duet::music {
namespace {

// Tokens: C 1, D 3, E 5, F 6, G 8, A 10, B 12, C# 2.
using namespace test; // tokens()

using Scores = std::array<int, kChordCount>; // C Dm Em F G Am Bdim

// C x6, E x5, G x5. C (C E G) 16; Dm (D F A) 0; Em (E G B) 10; F (F A C) 6; G (G B D) 5;
// Am (A C E) 11; Bdim (B D F) 0.
TEST(TemplateModel, ScoresCountCoveredSteps) {
    const BarTokens bar = tokens({1, 1, 1, 1, 1, 1, 5, 5, 5, 5, 5, 8, 8, 8, 8, 8});
    EXPECT_EQ(TemplateModel::scores(bar), (Scores{16, 0, 10, 6, 5, 11, 0}));
    EXPECT_EQ(TemplateModel::predict(bar), Chord::C);
}

// Rests and notes outside C major (C#) score nothing: C# x8, rests x4, A x4 ->
// Dm 4, F 4, Am 4, the rest 0.
TEST(TemplateModel, RestsAndChromaticNotesScoreNothing) {
    const BarTokens bar = tokens({2, 2, 2, 2, 2, 2, 2, 2, 0, 0, 0, 0, 10, 10, 10, 10});
    EXPECT_EQ(TemplateModel::scores(bar), (Scores{0, 4, 0, 4, 0, 4, 0}));
}

// D x4, F x4, A x4, B x4: C 0; Dm D+F+A = 12; Em B = 4; F F+A = 8; G B+D = 8; Am A = 4;
// Bdim B+D+F = 12. Dm and Bdim tie at 12: Dm comes first in the order, a previous Bdim stays.
TEST(TemplateModel, TieBetweenTheBestTwoFollowsOrderOrPrevious) {
    const BarTokens bar = tokens({3, 3, 3, 3, 6, 6, 6, 6, 10, 10, 10, 10, 12, 12, 12, 12});
    EXPECT_EQ(TemplateModel::scores(bar), (Scores{0, 12, 4, 8, 8, 4, 12}));
    EXPECT_EQ(TemplateModel::predict(bar), Chord::Dm);
    EXPECT_EQ(TemplateModel::predict(bar, Chord::Bdim), Chord::Bdim);
}

TEST(TemplateModel, SilentBarKeepsThePreviousChordOrC) {
    EXPECT_EQ(TemplateModel::predict(BarTokens{}), Chord::C);
    EXPECT_EQ(TemplateModel::predict(BarTokens{}, Chord::Am), Chord::Am);
    EXPECT_EQ(TemplateModel::predict(BarTokens{}, Chord::Bdim), Chord::Bdim);
    EXPECT_EQ(TemplateModel::scores(BarTokens{}), (Scores{0, 0, 0, 0, 0, 0, 0}));
}

// C x4, D E F G A B x2: C = 4+2+2 = 8, Dm = 2+2+2 = 6, Em = 6, F = 2+2+4 = 8, G = 6,
// Am = 2+4+2 = 8, Bdim = 6. C, F and Am tie at 8.
TEST(TemplateModel, TieGoesToThePreviousChordWhenAmongTheBest) {
    const BarTokens bar = tokens({1, 1, 1, 1, 3, 3, 5, 5, 6, 6, 8, 8, 10, 10, 12, 12});
    EXPECT_EQ(TemplateModel::scores(bar), (Scores{8, 6, 6, 8, 6, 8, 6}));
    EXPECT_EQ(TemplateModel::predict(bar), Chord::C);
    EXPECT_EQ(TemplateModel::predict(bar, Chord::F), Chord::F);
    EXPECT_EQ(TemplateModel::predict(bar, Chord::Am), Chord::Am);
    // G scores 6, not among the best: the order decides, C first.
    EXPECT_EQ(TemplateModel::predict(bar, Chord::G), Chord::C);
}

// The order C, G, F, Am, Dm, Em, Bdim, one adjacent pair at a time (scores by hand):
//   G x16: C 16, Em 16, G 16, others 0 -> C before G (and Em).
//   B x8, A x8: Em 8, G 8, Bdim 8, Dm 8, F 8, Am 8, C 0 -> G before F.
//   A x16: Dm 16, F 16, Am 16 -> F before Am.
//   A x8, D x4, E x4: Dm 12, Am 12, F 8, C 4, G 4, Em 4, Bdim 4 -> Am before Dm.
//   D x1, E x2, F x2, G x1, A x1, B x1, 8 rests: Dm 4, Em 4, Bdim 4, C F G Am 3 -> Dm before Em.
//   E x4, F x4, B x8: Em 12, Bdim 12, G 8, C 4, Dm 4, F 4, Am 4 -> Em before Bdim.
TEST(TemplateModel, TieOrderWithoutPrevious) {
    const BarTokens g_only = tokens({8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8});
    EXPECT_EQ(TemplateModel::scores(g_only), (Scores{16, 0, 16, 0, 16, 0, 0}));
    EXPECT_EQ(TemplateModel::predict(g_only), Chord::C);

    const BarTokens b_and_a =
        tokens({12, 12, 12, 12, 12, 12, 12, 12, 10, 10, 10, 10, 10, 10, 10, 10});
    EXPECT_EQ(TemplateModel::scores(b_and_a), (Scores{0, 8, 8, 8, 8, 8, 8}));
    EXPECT_EQ(TemplateModel::predict(b_and_a), Chord::G);

    const BarTokens a_only =
        tokens({10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10});
    EXPECT_EQ(TemplateModel::scores(a_only), (Scores{0, 16, 0, 16, 0, 16, 0}));
    EXPECT_EQ(TemplateModel::predict(a_only), Chord::F);

    const BarTokens a_d_e = tokens({10, 10, 10, 10, 10, 10, 10, 10, 3, 3, 3, 3, 5, 5, 5, 5});
    EXPECT_EQ(TemplateModel::scores(a_d_e), (Scores{4, 12, 4, 8, 4, 12, 4}));
    EXPECT_EQ(TemplateModel::predict(a_d_e), Chord::Am);

    const BarTokens sparse = tokens({3, 0, 5, 0, 5, 0, 6, 0, 6, 0, 8, 0, 10, 0, 12, 0});
    EXPECT_EQ(TemplateModel::scores(sparse), (Scores{3, 4, 4, 3, 3, 3, 4}));
    EXPECT_EQ(TemplateModel::predict(sparse), Chord::Dm);

    const BarTokens e_f_b = tokens({5, 5, 5, 5, 6, 6, 6, 6, 12, 12, 12, 12, 12, 12, 12, 12});
    EXPECT_EQ(TemplateModel::scores(e_f_b), (Scores{4, 4, 12, 4, 8, 4, 12}));
    EXPECT_EQ(TemplateModel::predict(e_f_b), Chord::Em);
}

// A bar whose notes fit no chord (C# only) ties every chord at 0: the previous chord stays, or C.
TEST(TemplateModel, NoCoverageKeepsThePreviousChordOrC) {
    const BarTokens bar = tokens({2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2});
    EXPECT_EQ(TemplateModel::predict(bar), Chord::C);
    EXPECT_EQ(TemplateModel::predict(bar, Chord::Em), Chord::Em);
}

TEST(TemplateModel, BadInputThrows) {
    BarTokens bad{};
    bad[3] = 13;
    EXPECT_THROW(TemplateModel::scores(bad), std::invalid_argument);
    EXPECT_THROW(TemplateModel::predict(bad), std::invalid_argument);
    EXPECT_THROW(TemplateModel::predict(BarTokens{}, static_cast<Chord>(9)), std::invalid_argument);
}

} // namespace
} // namespace duet::music
