// The listening chooser on cases worked by hand. A harmony model with α = 0.7 so that
// F(c | c') = 0.7 |c ∩ c'| / 3 + 0.3 (3 - |c ∩ c'|) / 9: a chord scores 0.7 against itself, 0.5
// against one sharing two notes, 0.3 against one sharing one, 0.1 against one sharing none.
// Those cases leave the consonance out (shares()); its own test weighs it.
#include "accompany/chord_chooser.hpp"
#include "allocation/allocation_counter.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

using music::Chord;

std::size_t at(Chord c) {
    return static_cast<std::size_t>(music::index(c));
}

model::ChordProbabilities only(std::initializer_list<std::pair<Chord, float>> mass) {
    model::ChordProbabilities p{};
    for (const auto& [c, m] : mass)
        p[at(c)] = m;
    return p;
}

music::Token token(int pitch_class) {
    return static_cast<music::Token>(pitch_class + 1);
}

/// A model whose chords change only at the bar line, with probability `change`, uniformly.
HarmonyModel bar_changes(double change) {
    HarmonyModel h;
    h.change_at.fill(0.0);
    h.change_at[0] = change;
    for (std::size_t c = 0; c < h.after.size(); ++c)
        for (std::size_t d = 0; d < h.after.size(); ++d)
            h.after[c][d] = c == d ? 0.0 : 1.0 / 6.0;
    h.chord_tone_share = 0.7;
    return h;
}

/// A chooser that takes the model's word at the bar line (β = 1, a full change) and hears
/// nothing else yet.
/// The default tuning without the consonance term: a fit is the expected share of chord tones.
ChooserTuning shares() {
    ChooserTuning t;
    t.consonance_weight = 0.0;
    return t;
}

ChordChooser told(const model::ChordProbabilities& prior, ChooserTuning tuning = shares()) {
    tuning.model_weight = 1.0;
    ChordChooser chooser(tuning, bar_changes(1.0));
    chooser.enter(0, &prior);
    return chooser;
}

TEST(ChordChooser, ExpectedFitCountsSharedNotes) {
    const ChordChooser chooser = told(only({{Chord::C, 1.0f}}));
    const auto fit = chooser.expected_fit(chooser.forecast());
    EXPECT_NEAR(fit[at(Chord::C)], 0.7, 1e-3);
    EXPECT_NEAR(fit[at(Chord::Am)], 0.7 * 2 / 3 + 0.3 / 9, 1e-3); // A C E: C, E shared
    EXPECT_NEAR(fit[at(Chord::G)], 0.7 / 3 + 0.3 * 2 / 9, 1e-3);  // G B D: G shared
    EXPECT_NEAR(fit[at(Chord::Dm)], 0.3 * 3 / 9, 1e-3);           // D F A: none
}

TEST(ChordChooser, WhenUnsureChoosesTheChordSharingMostWithTheLikelyOnes) {
    // P(C) 0.4, P(Am) 0.3, P(F) 0.3: C scores 0.4·0.7 + 0.3·0.5 + 0.3·0.3 = 0.52,
    // Am 0.4·0.5 + 0.3·0.7 + 0.3·0.5 = 0.56, F 0.4·0.3 + 0.3·0.5 + 0.3·0.7 = 0.48.
    const ChordChooser chooser =
        told(only({{Chord::C, 0.4f}, {Chord::Am, 0.3f}, {Chord::F, 0.3f}}));
    const auto fit = chooser.expected_fit(chooser.forecast());
    EXPECT_NEAR(fit[at(Chord::C)], 0.52, 1e-3);
    EXPECT_NEAR(fit[at(Chord::Am)], 0.56, 1e-3);
    EXPECT_NEAR(fit[at(Chord::F)], 0.48, 1e-3);
    EXPECT_EQ(chooser.choose(std::nullopt), Chord::Am); // not the argmax, C
}

TEST(ChordChooser, AChangeGoesOnlyToACredibleChord) {
    // P(C) 0.45, P(G) 0.45, P(Em) 0.1: Em shares two notes with each, so it scores
    // 0.45·0.5 + 0.45·0.5 + 0.1·0.7 = 0.52 against C's 0.45·0.7 + 0.45·0.3 + 0.1·0.5 = 0.50 (and
    // G's, the same). But Em is not credible (0.1 < 0.5 · 0.45): C is chosen, the lower index of
    // the tie. Sounding already, Em is kept: the change cost protects it whatever its share.
    const auto prior = only({{Chord::C, 0.45f}, {Chord::G, 0.45f}, {Chord::Em, 0.1f}});
    const ChordChooser chooser = told(prior);
    const auto fit = chooser.expected_fit(chooser.forecast());
    EXPECT_NEAR(fit[at(Chord::Em)], 0.52, 1e-3);
    EXPECT_NEAR(fit[at(Chord::C)], 0.50, 1e-3);
    EXPECT_NEAR(fit[at(Chord::G)], 0.50, 1e-3);
    EXPECT_EQ(chooser.choose(std::nullopt), Chord::C);
    EXPECT_EQ(chooser.choose(Chord::Em), Chord::Em);
    // With every chord credible (credible_share 0) the hedge wins.
    ChooserTuning any = shares();
    any.credible_share = 0.0;
    EXPECT_EQ(told(prior, any).choose(std::nullopt), Chord::Em);
    // At 0.2 Em (0.1 ≥ 0.09) is credible again.
    ChooserTuning loose = shares();
    loose.credible_share = 0.2;
    EXPECT_EQ(told(prior, loose).choose(std::nullopt), Chord::Em);
}

TEST(ChordChooser, ANearChoiceWeighsConsonanceToBreakATieOfSharedNotes) {
    // P(F) = P(Am) = 0.5: each holds 0.5 · 0.7 + 0.5 · 0.5 = 0.6 of the melody (F A C, A C E),
    // a tie that goes to the lower index, F. The melody expected is 0.7/3 on A and C, 0.7/6 +
    // 0.3/18 on F and E, 0.3/9 on the other eight. Its mean consonance against F's tones (F A C) is
    // 19/45, against Am's (A C E) 13/30 (music::consonance, summed over each pitch class's
    // intervals to the three tones). With weight 0.15, Am scores 0.6 + 0.15 · 13/30 = 0.665 and
    // F 0.6 + 0.15 · 19/45 = 0.66333.
    ChooserTuning tuning = shares();
    tuning.consonance_weight = 0.15;
    const ChordChooser chooser = told(only({{Chord::F, 0.5f}, {Chord::Am, 0.5f}}), tuning);
    // (The model's probabilities are floored at 1e-4, so the other five chords keep a little.)
    const auto fit = chooser.expected_fit(chooser.forecast());
    EXPECT_NEAR(fit[at(Chord::Am)], 0.6 + 0.15 * 13.0 / 30.0, 1e-3);
    EXPECT_NEAR(fit[at(Chord::F)], 0.6 + 0.15 * 19.0 / 45.0, 1e-3);
    EXPECT_NEAR(fit[at(Chord::Am)] - fit[at(Chord::F)], 0.15 * (13.0 / 30.0 - 19.0 / 45.0), 1e-4);
    EXPECT_EQ(chooser.choose(std::nullopt), Chord::Am);
    // A forecast (forecast_steps ahead or more) does not hear it: the tie, and F.
    const int far = tuning.forecast_steps;
    const auto plain = chooser.expected_fit(chooser.forecast(far), far);
    EXPECT_NEAR(plain[at(Chord::Am)], 0.6, 1e-3);
    EXPECT_NEAR(plain[at(Chord::Am)], plain[at(Chord::F)], 1e-9);
    EXPECT_EQ(chooser.choose(std::nullopt, far), Chord::F);
    // Weight 0: the tie again.
    EXPECT_EQ(told(only({{Chord::F, 0.5f}, {Chord::Am, 0.5f}})).choose(std::nullopt), Chord::F);
}

TEST(ChordChooser, TheChordRecalledWithABarWeighsInAtItsLine) {
    // Every chord as likely, a change at every bar line to any other: with recall_chord_weight 4
    // the recalled Dm is 4 / (4 + 6) = 0.4 at the next bar line, each other 0.1, in the forecast
    // across it and once there. The bar line after it has forgotten it: each chord is a change
    // from the six others, Dm 0.6 / 6 = 0.1 and each other 0.9 / 6 = 0.15 (heard again, Dm
    // would be 0.4 / 1.3).
    // A chooser with that weight at the last step of a bar, hearing nothing, told of Dm.
    const auto at_bar_end = [](double weight) {
        ChooserTuning tuning = shares();
        tuning.recall_chord_weight = weight;
        ChordChooser chooser(tuning, bar_changes(1.0));
        for (int step = 0; step < music::kStepsPerBar; ++step)
            chooser.enter(step);
        chooser.expect_next_chord(Chord::Dm);
        return chooser;
    };
    ChordChooser chooser = at_bar_end(4.0);
    EXPECT_NEAR(chooser.forecast(1)[at(Chord::Dm)], 0.4, 1e-6);
    EXPECT_NEAR(chooser.forecast(1)[at(Chord::G)], 0.1, 1e-6);
    EXPECT_NEAR(chooser.forecast(0)[at(Chord::Dm)], 1.0 / 7.0, 1e-6); // not before the line
    chooser.enter(0);
    EXPECT_NEAR(chooser.forecast()[at(Chord::Dm)], 0.4, 1e-6);
    for (int step = 1; step < music::kStepsPerBar; ++step)
        chooser.enter(step);
    chooser.enter(0);
    EXPECT_NEAR(chooser.forecast()[at(Chord::Dm)], 0.1, 1e-6);
    EXPECT_NEAR(chooser.forecast()[at(Chord::G)], 0.15, 1e-6);
    // Weight 1: not heard.
    EXPECT_NEAR(at_bar_end(1.0).forecast(1)[at(Chord::Dm)], 1.0 / 7.0, 1e-6);
}

TEST(ChordChooser, FarAheadTheMelodysOwnPitchClassesWeighIn) {
    // 16 sixteenths of C heard: with song_prior 32 the song's histogram weighs 16 / 48 = 1/3 far
    // ahead, so w(C) = (2/3) / 12 + 1/3 = 7/18 and every other class 1/18. Under G (G B D, whose
    // tones weigh 3/18, the others 15/18) a C chord scores α w(G) / (3/18) for G plus
    // (1 - α) (w(C) + w(E)) / (15/18) for C and E: 0.7 / 3 + 0.3 · 8/15 = 0.39333, where an even
    // spread gives 0.7 / 3 + 0.3 · 2/9 = 0.3. A choice for the next step is unchanged.
    ChordChooser chooser(shares(), bar_changes(0.0));
    for (int step = 0; step < music::kStepsPerBar; ++step) {
        chooser.enter(step);
        chooser.hear(token(0));
    }
    const auto g = only({{Chord::G, 1.0f}});
    EXPECT_NEAR(chooser.expected_fit(g, 16)[at(Chord::C)], 0.7 / 3 + 0.3 * 8 / 15, 1e-6);
    EXPECT_NEAR(chooser.expected_fit(g, 40)[at(Chord::C)], 0.7 / 3 + 0.3 * 8 / 15, 1e-6);
    EXPECT_NEAR(chooser.expected_fit(g, 1)[at(Chord::C)], 0.3, 1e-6);
    // Halfway along the ramp (2 to 16 steps), half the weight: w(C) = (5/6)/12 + 1/6 = 0.236111.
    const double w_c = (5.0 / 6.0) / 12.0 + 1.0 / 6.0, w_other = (5.0 / 6.0) / 12.0;
    EXPECT_NEAR(chooser.expected_fit(g, 9)[at(Chord::C)],
                0.7 / 3 + 0.3 * (w_c + w_other) / (1.0 - 3 * w_other), 1e-6);
    // The chord's own tones stay at α in all: G under G.
    EXPECT_NEAR(chooser.expected_fit(g, 16)[at(Chord::G)], 0.7, 1e-6);

    // A new phrase forgets the song; song_prior 0 never hears it.
    chooser.reset();
    EXPECT_NEAR(chooser.expected_fit(g, 16)[at(Chord::C)], 0.3, 1e-6);
    ChooserTuning deaf = shares();
    deaf.song_prior = 0.0;
    ChordChooser plain(deaf, bar_changes(0.0));
    for (int step = 0; step < music::kStepsPerBar; ++step) {
        plain.enter(step);
        plain.hear(token(0));
    }
    EXPECT_NEAR(plain.expected_fit(g, 16)[at(Chord::C)], 0.3, 1e-6);
}

TEST(ChordChooser, AChangeMustPayForItselfOverWhatIsLeftOfTheChord) {
    // With changes only at the bar line, a chord struck there sounds 16 sixteenths: a change
    // costing c sixteenths must win c / 16 of expected fit. C is 0.04 behind Am, F 0.08 behind.
    const auto prior = only({{Chord::C, 0.4f}, {Chord::Am, 0.3f}, {Chord::F, 0.3f}});
    ChooserTuning cheap;
    cheap.change_cost = 0.48; // 0.03 a sixteenth
    ChooserTuning dear;
    dear.change_cost = 0.8; // 0.05 a sixteenth
    EXPECT_EQ(told(prior, cheap).choose(Chord::C), Chord::Am);
    EXPECT_EQ(told(prior, dear).choose(Chord::C), Chord::C);
    EXPECT_EQ(told(prior, dear).choose(Chord::F), Chord::Am);
    // Twelve steps on, four sixteenths remain: the same gap costs four times as much.
    ChordChooser late = told(prior, cheap);
    for (int step = 1; step <= 12; ++step)
        late.enter(step);
    EXPECT_EQ(late.choose(Chord::C), Chord::C);
    EXPECT_EQ(late.choose(std::nullopt), Chord::Am);
}

TEST(ChordChooser, AChoiceMadeAheadPaysTheChangeCostOnlyWhereTheHarmonyWouldHold) {
    // Changes at the bar line for certain and on beat 2 (step 4) with probability 1/2, never
    // elsewhere; a change goes to any other chord evenly. Told C 0.4, Am 0.3, F 0.3 at the bar
    // line, at step 4 the forecast is C 0.25, Am and F 0.2083, the other four 0.0833 each (half
    // stays, half moves on by sixths). Am's expected fit there beats C's by
    // (0.125 + 0.1458 + 0.1042 + 0.0667) - (0.175 + 0.1042 + 0.0625 + 0.0833) = 0.0167.
    HarmonyModel h = bar_changes(1.0);
    h.change_at[4] = 0.5;
    ChooserTuning tuning;
    tuning.model_weight = 1.0;
    const auto prior = only({{Chord::C, 0.4f}, {Chord::Am, 0.3f}, {Chord::F, 0.3f}});
    ChordChooser probe(tuning, h);
    probe.enter(0, &prior);
    const auto fit = probe.expected_fit(probe.forecast(4), 4);
    const double gap = fit[at(Chord::Am)] - fit[at(Chord::C)];
    EXPECT_NEAR(gap, 0.0167, 1e-3);
    // A chord struck on step 4 sounds 12 sixteenths (to the bar line): the whole margin is
    // cost / 12, the forecast's half of it. A cost of 16 gaps puts the gap between the two.
    tuning.change_cost = 16.0 * gap;
    ChordChooser at_bar_line(tuning, h); // choosing four steps ahead
    at_bar_line.enter(0, &prior);
    EXPECT_EQ(at_bar_line.choose(Chord::C, 4), Chord::Am);
    ChordChooser just_before(tuning, h); // the same step, one ahead
    just_before.enter(0, &prior);
    for (int step = 1; step <= 3; ++step)
        just_before.enter(step);
    EXPECT_EQ(just_before.choose(Chord::C, 1), Chord::C);
    // Never a forecast: the whole cost four steps ahead too.
    tuning.forecast_steps = 4 * music::kStepsPerBar + 1;
    ChordChooser whole(tuning, h);
    whole.enter(0, &prior);
    EXPECT_EQ(whole.choose(Chord::C, 4), Chord::C);
}

TEST(ChordChooser, WhatIsHeardOutweighsAWrongModel) {
    // The model says C at the bar line; then a whole beat of A, which C does not hold: A is in
    // F, Am and Dm only. With no change possible within the bar the belief moves among the
    // chords the bar line left possible.
    ChordChooser chooser = told(only({{Chord::C, 0.7f}, {Chord::F, 0.15f}, {Chord::Dm, 0.15f}}));
    EXPECT_EQ(chooser.choose(Chord::C), Chord::C);
    for (int step = 0; step < 4; ++step) {
        chooser.hear(token(9));
        chooser.enter(step + 1);
    }
    EXPECT_EQ(chooser.step(), 4);
    EXPECT_FALSE(chooser.heard());
    const Chord now = chooser.choose(Chord::C);
    EXPECT_TRUE(now == Chord::F || now == Chord::Dm) << music::name(now);
    // One emission per step: hearing twice counts once.
    ChordChooser twice = told(only({{Chord::C, 0.5f}, {Chord::F, 0.5f}}));
    twice.hear(token(9));
    const auto once = twice.forecast();
    twice.hear(token(9));
    EXPECT_EQ(twice.forecast(), once);
}

TEST(ChordChooser, TheForecastCrossesTheBarLineWithTheNextBarsModel) {
    // Sure of C now; at the bar line the chord changes for certain (bar_changes(1)), and the next
    // bar's model says G.
    ChordChooser chooser = told(only({{Chord::C, 1.0f}}));
    for (int step = 1; step < 16; ++step)
        chooser.enter(step);
    const auto next = only({{Chord::G, 1.0f}});
    EXPECT_EQ(chooser.choose(Chord::C, 0, &next), Chord::C); // still this bar
    const auto p = chooser.forecast(1, &next);
    EXPECT_GT(p[at(Chord::G)], 0.99f);
    EXPECT_EQ(chooser.choose(Chord::C, 1, &next), Chord::G);
}

TEST(ChordChooser, ANoteJustStruckIsHeardOnTheStepItIsFor) {
    // Nothing known, E struck: C, Em and Am hold it; C shares two notes with each of the others
    // (E G with Em, C E with Am), so it has the highest expected fit.
    ChordChooser chooser({}, bar_changes(1.0));
    EXPECT_EQ(chooser.choose(std::nullopt, 0, nullptr, token(4)), Chord::C);
    EXPECT_FALSE(chooser.heard()); // `also` is not kept
    const auto p = chooser.forecast(0, nullptr, token(4));
    EXPECT_GT(p[at(Chord::Em)], p[at(Chord::G)]);
}

TEST(ChordChooser, ThePop909ModelChangesChordsOnStrongBeats) {
    const HarmonyModel& h = HarmonyModel::pop909();
    EXPECT_GT(h.change_at[0], h.change_at[8]);
    EXPECT_GT(h.change_at[8], h.change_at[4]);
    EXPECT_LT(h.change_at[1], 0.001);
    for (const auto& row : h.after) {
        double total = 0.0;
        for (const double v : row)
            total += v;
        EXPECT_NEAR(total, 1.0, 1e-5);
    }
    // G goes home to C most often.
    EXPECT_EQ(std::max_element(h.after[at(Chord::G)].begin(), h.after[at(Chord::G)].end()) -
                  h.after[at(Chord::G)].begin(),
              static_cast<long>(at(Chord::C)));
}

TEST(ChordChooser, BadInputChangesNothingAndNothingAllocates) {
    model::ChordProbabilities bad{};
    bad.fill(std::numeric_limits<float>::quiet_NaN());
    ChooserTuning tuning;
    tuning.evidence_weight = std::numeric_limits<double>::infinity();
    tuning.model_weight = -1.0;
    ChordChooser chooser(tuning);
    const duet::test::CountAllocations counter;
    chooser.enter(0, &bad);
    chooser.hear(200);
    chooser.enter(99);
    const Chord c = chooser.choose(std::nullopt, 1000, &bad, 99);
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_FALSE(chooser.heard());
    EXPECT_EQ(chooser.step(), 15);
    EXPECT_TRUE(model::valid_chord(c).has_value());
    for (const float p : chooser.forecast())
        EXPECT_TRUE(std::isfinite(p));
}

} // namespace
} // namespace duet::accompany
