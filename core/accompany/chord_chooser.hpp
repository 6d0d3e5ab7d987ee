#pragma once

#include "accompany/harmony_model.hpp"
#include "model/chord_model.hpp"
#include "music/chord.hpp"
#include "music/token.hpp"

#include <array>
#include <optional>

namespace duet::accompany {

/// How the chooser weighs the accompanist's model against what it hears.
struct ChooserTuning {
    /// The exponent on each heard sixteenth's emission (1: each sixteenth is one observation).
    double evidence_weight = 1.0;
    /// The exponent, relative to evidence_weight, on a sixteenth that holds the pitch class of
    /// the one before: a held note is one note, so its later sixteenths say less than its first.
    double hold_weight = 0.25;
    /// β: the exponent on the accompanist model's probabilities for a bar, multiplied into the
    /// harmony model's own forecast at that bar line (0: the model is not heard).
    double model_weight = 0.5;
    /// What a change of chord costs, in melody sixteenths: the sounding chord is kept unless
    /// another's expected fit, over the sixteenths a chord struck then is expected to sound before
    /// the harmony moves on, is higher by this many. The hysteresis that keeps chords from flipping
    /// back and forth, least where the harmony usually changes (a bar line) and most just before.
    double change_cost = 1.5;
    /// A choice made at least this many steps ahead is a forecast (as at the arm's lead, a second
    /// early): it chases no note just heard, so it pays the change cost only in the measure that
    /// the harmony would hold at its step, 1 − change_at (at a bar line, where POP909's harmony
    /// changes 78 % of the time, a fifth of it). Choices for the next step or so pay it whole.
    /// 4 * kStepsPerBar + 1: never.
    int forecast_steps = 4;
    /// The exponent on each sixteenth of a recalled passage (expect_next_bar), heard ahead as
    /// soft evidence for the half bar a choice is for (0: recall is not heard).
    double recall_weight = 1.5;
    /// How the melody's own pitch classes weigh in the expected fit of a choice made ahead:
    /// which chord tone, and which other tone, the melody plays under a chord. After n heard
    /// sixteenths of the phrase the song's histogram has weight n / (n + song_prior), times a
    /// ramp from 0 at song_from steps ahead to 1 at song_horizon, against an even spread over
    /// the twelve (song_prior 0: not heard). Far ahead, where the forecast is unsure, this
    /// prefers the chords whose tones the melody plays most (the tonic's, in most songs); a
    /// choice for the next step or the one after is made from what was just heard alone. At the
    /// robot's lead it lifts note-in-chord by 3 points on POP909 validation songs and leaves the
    /// synth's lead 0 as it was (docs/model-report.md).
    double song_prior = 32.0;
    double song_from = 2.0;
    double song_horizon = 16.0;
    /// Which chords a change may go to: those whose forecast probability is at least this share
    /// of the likeliest's (0: any). The hedge of the expected fit is then a chord that could be
    /// the harmony, between the likely ones, never one the forecast rules out because it shares
    /// notes with two likely ones (Em between C and G: Em for the first eight bars of Ode to Joy
    /// at the robot's lead). The chord sounding is kept by the change cost whatever its share.
    double credible_share = 0.5;
    /// How much a chord's expected consonance with the melody adds to its expected fit, for a
    /// choice made less than forecast_steps ahead: the mean, over the melody the forecast expects
    /// and the chord's three tones, of music::consonance (PCS, Yeh et al. 2021), times this. Of
    /// two chords that hold the expected notes about as well, the one whose tones clash less with
    /// the rest of them. On POP909 validation songs at lead 0 it raised every fit metric (note-in-
    /// chord 0.725 → 0.734, PCS 0.569 → 0.578) and on the bundled tunes too (strict 63.6 → 69.5 %);
    /// heard far ahead, at the robot's lead, it lowered them, so a forecast does not hear it
    /// (docs/model-report.md). 0: not heard.
    double consonance_weight = 0.15;
    /// How much more likely the chord struck with a recalled bar the time before
    /// (expect_next_chord) is made at that bar's line: its probability is multiplied by this (1:
    /// not heard). A passage played again tends to get the chords it got before. Chosen on the
    /// validation songs (1, 2, 4, 8): at 2, strict accuracy on the bundled tunes 69.5 → 73.1 % at
    /// lead 0 and 54.7 → 57.2 % at the robot's lead, POP909's unchanged but for 26.2 → 26.6 % at
    /// the robot's lead; note-in-chord within 0.003 everywhere. Larger weights chased the first
    /// time's mistakes (docs/model-report.md).
    double recall_chord_weight = 2.0;
};

/// Chooses the chord to strike from what has been heard, sixteenth by sixteenth: the forward
/// filter of a hidden Markov model whose hidden state is the chord sounding (HarmonyModel: a
/// chord holds, or changes with the probability of its place in the bar, by a bigram) and whose
/// observation is the melody's pitch class (α/3 for each chord tone, (1 - α)/9 for each other
/// pitch class, a rest observes nothing). At each bar line the accompanist's model (the LSTM or
/// the template, from the bar before) weighs in with β.
///
/// A choice is made for a step at or after the current one (the lead: a stroke is committed
/// before it sounds) from the forecast there, as the chord with the highest expected fit:
/// Σ_c' P(c') F(c | c'), F(c | c') = α |c ∩ c'| / 3 + (1 - α)(3 - |c ∩ c'|) / 9, the share of
/// melody sixteenths expected to be its chord tones if c' sounded. Where the forecast is unsure
/// this prefers the credible chord (credible_share) that shares most notes with the likely ones,
/// and the chord sounding now
/// is kept unless another beats it by change_cost sixteenths over the chord's expected remaining
/// duration (from the harmony model's change probabilities). For a choice made ahead, the share
/// of each pitch class among a chord's tones and among the others moves towards the melody's
/// own histogram (song_prior, song_horizon). A choice for the next steps also weighs how
/// consonant each chord is with the melody expected (consonance_weight).
///
/// Fixed-size state: nothing allocates, locks or throws.
class ChordChooser {
public:
    explicit ChordChooser(const ChooserTuning& tuning = {},
                          const HarmonyModel& harmony = HarmonyModel::pop909()) noexcept;

    /// A new phrase: nothing known, at step 0 of its first bar, unheard.
    void reset() noexcept;
    /// Moves on to `step` (0..15; 0 is a bar line, where `bar_prior`, when given, weighs in).
    void enter(int step, const model::ChordProbabilities* bar_prior = nullptr) noexcept;
    /// What the melody played on the current step; rests observe nothing, tokens over 12 are
    /// ignored. Once per step: a second call is ignored. A bar that departs from its recalled
    /// passage on more than kRecallMismatches steps stops expecting it.
    void hear(music::Token token) noexcept;
    /// What the melody is expected to play in the next bar (a passage played before, from
    /// BarMemory), or none. From that bar line on, a choice for a step also hears the expected
    /// sixteenths from that step to the end of its half bar, each with recall_weight.
    void expect_next_bar(const std::optional<music::BarTokens>& tokens) noexcept;
    /// The chord struck with that bar the time before (BarMemory::recall), or none:
    /// at the next bar line it weighs in with recall_chord_weight.
    void expect_next_chord(std::optional<music::Chord> chord) noexcept;
    [[nodiscard]] bool expecting() const noexcept { return expected_.has_value(); }
    static constexpr int kRecallMismatches = 2;

    /// The current step (0..15) and whether it has been heard.
    [[nodiscard]] int step() const noexcept { return step_; }
    [[nodiscard]] bool heard() const noexcept { return heard_; }

    /// P(chord at `ahead` steps after the current one | heard so far), with the model's
    /// probabilities for the next bar when the forecast crosses a bar line, and `also` (a note
    /// just struck) observed on that step.
    [[nodiscard]] model::ChordProbabilities
    forecast(int ahead = 0, const model::ChordProbabilities* next_bar_prior = nullptr,
             music::Token also = music::kRest) const noexcept;
    /// The likelihood of hearing `token` under each chord, as hear() weighs it: a rest or a token
    /// over 12 observes nothing (all 1); `held`: it holds the pitch class of the step before.
    [[nodiscard]] std::array<double, music::kChordCount> emission(music::Token token,
                                                                  bool held) const noexcept;
    /// The expected fit of each chord under a distribution, for a choice `ahead` steps from now:
    /// its expected share of chord tones, plus, under forecast_steps ahead, consonance_weight
    /// times its expected consonance.
    [[nodiscard]] std::array<double, music::kChordCount>
    expected_fit(const model::ChordProbabilities& p, int ahead = 0) const noexcept;
    /// The chord to strike `ahead` steps from now, with `sounding` the chord that sounds then.
    [[nodiscard]] music::Chord choose(std::optional<music::Chord> sounding, int ahead = 0,
                                      const model::ChordProbabilities* next_bar_prior = nullptr,
                                      music::Token also = music::kRest) const noexcept;

    [[nodiscard]] const ChooserTuning& tuning() const noexcept { return tuning_; }
    [[nodiscard]] const HarmonyModel& harmony() const noexcept { return harmony_; }

private:
    using Belief = std::array<double, music::kChordCount>;
    /// Into `into_step`; at a bar line with the model's `bar_prior` and the `recalled` chord.
    void transition(Belief& b, int into_step, const model::ChordProbabilities* bar_prior,
                    std::optional<music::Chord> recalled = std::nullopt) const noexcept;
    /// One heard sixteenth; `held`: it holds the pitch class of the one before.
    void observe(Belief& b, music::Token token, bool held) const noexcept;
    /// The recalled sixteenths of `bar` (current or next) from `step` to the end of its half bar.
    void anticipate(Belief& b, const std::optional<music::BarTokens>& bar, int step) const noexcept;

    ChooserTuning tuning_;
    HarmonyModel harmony_;
    double emit_in_ = 0.0, emit_out_ = 0.0;     ///< weighted emissions of a chord tone / another
    double recall_in_ = 1.0, recall_out_ = 1.0; ///< the same for a recalled sixteenth
    double hold_in_ = 1.0, hold_out_ = 1.0;     ///< the same for a sixteenth that holds a note
    music::Token last_heard_ = music::kRest;    ///< the step heard before
    std::optional<music::BarTokens> expected_, expected_next_;
    std::optional<music::Chord> recalled_next_;
    int mismatches_ = 0;
    /// The expected sixteenths a chord struck on each step sounds before the harmony changes.
    std::array<double, music::kStepsPerBar> remaining_{};
    /// music::consonance of each pitch class against each chord, the mean over its three tones.
    std::array<std::array<double, 12>, music::kChordCount> consonance_{};
    Belief belief_{};
    std::array<double, 12> song_pcs_{}; ///< melody sixteenths heard, by pitch class
    double song_count_ = 0.0;
    int step_ = 0;
    bool heard_ = false;
};

} // namespace duet::accompany
