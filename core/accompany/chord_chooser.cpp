#include "accompany/chord_chooser.hpp"

#include <algorithm>
#include <cmath>

namespace duet::accompany {

namespace {

constexpr std::size_t kChords = music::kChordCount;
/// Model probabilities are floored here, so a class the model rules out can still win on what is
/// heard.
constexpr double kProbabilityFloor = 1e-4;

double finite_in(double v, double fallback, double low, double high) noexcept {
    return std::isfinite(v) ? std::clamp(v, low, high) : fallback;
}

void normalise(std::array<double, kChords>& b) noexcept {
    double total = 0.0;
    for (const double v : b)
        total += v;
    if (!(total > 0.0) || !std::isfinite(total)) {
        b.fill(1.0 / kChords);
        return;
    }
    for (double& v : b)
        v /= total;
}

/// The likelihood of one melody sixteenth under each chord: `in` for the chords holding its pitch
/// class, `out` for the others; a rest or a token over 12 observes nothing (all 1).
std::array<double, kChords> likelihood(music::Token token, double in, double out) noexcept {
    std::array<double, kChords> l{};
    l.fill(1.0);
    if (token == music::kRest || token >= music::kTokenValues)
        return l;
    const unsigned bit = 1U << music::pitch_class(token);
    for (std::size_t c = 0; c < kChords; ++c)
        l[c] = (music::pitch_class_mask(music::kAllChords[c]) & bit) != 0 ? in : out;
    return l;
}

/// Multiplies the belief by the emission of one melody sixteenth (likelihood()).
void emit(std::array<double, kChords>& b, music::Token token, double in, double out) noexcept {
    if (token == music::kRest || token >= music::kTokenValues)
        return;
    const std::array<double, kChords> l = likelihood(token, in, out);
    for (std::size_t c = 0; c < kChords; ++c)
        b[c] *= l[c];
    normalise(b);
}

} // namespace

ChordChooser::ChordChooser(const ChooserTuning& tuning, const HarmonyModel& harmony) noexcept
    : harmony_(harmony) {
    const ChooserTuning d;
    tuning_.evidence_weight = finite_in(tuning.evidence_weight, d.evidence_weight, 0.0, 4.0);
    tuning_.model_weight = finite_in(tuning.model_weight, d.model_weight, 0.0, 4.0);
    tuning_.change_cost = finite_in(tuning.change_cost, d.change_cost, 0.0, 16.0);
    tuning_.recall_weight = finite_in(tuning.recall_weight, d.recall_weight, 0.0, 4.0);
    tuning_.hold_weight = finite_in(tuning.hold_weight, d.hold_weight, 0.0, 1.0);
    tuning_.song_prior = finite_in(tuning.song_prior, d.song_prior, 0.0, 1.0e6);
    tuning_.song_horizon = finite_in(tuning.song_horizon, d.song_horizon, 0.0, 64.0);
    tuning_.song_from = finite_in(tuning.song_from, d.song_from, 0.0, 64.0);
    tuning_.credible_share = finite_in(tuning.credible_share, d.credible_share, 0.0, 1.0);
    tuning_.consonance_weight = finite_in(tuning.consonance_weight, d.consonance_weight, 0.0, 4.0);
    tuning_.recall_chord_weight =
        finite_in(tuning.recall_chord_weight, d.recall_chord_weight, 1.0, 1.0e3);
    tuning_.forecast_steps = std::clamp(tuning.forecast_steps, 1, 4 * music::kStepsPerBar + 1);
    harmony_.chord_tone_share = finite_in(harmony.chord_tone_share, 0.7, 0.25, 0.99);
    const double a = harmony_.chord_tone_share;
    emit_in_ = std::pow(a / 3.0, tuning_.evidence_weight);
    emit_out_ = std::pow((1.0 - a) / 9.0, tuning_.evidence_weight);
    hold_in_ = std::pow(a / 3.0, tuning_.evidence_weight * tuning_.hold_weight);
    hold_out_ = std::pow((1.0 - a) / 9.0, tuning_.evidence_weight * tuning_.hold_weight);
    recall_in_ = std::pow(a / 3.0, tuning_.recall_weight);
    recall_out_ = std::pow((1.0 - a) / 9.0, tuning_.recall_weight);
    for (std::size_t c = 0; c < kChords; ++c)
        for (std::size_t pc = 0; pc < 12; ++pc) {
            double sum = 0.0;
            for (const int tone : music::pitch_classes(music::kAllChords[c]))
                sum += music::consonance(static_cast<int>(pc), tone);
            consonance_[c][pc] = sum / 3.0;
        }
    // remaining(s) = 1 + (1 - q(s+1)) remaining(s+1), round the bar until it settles.
    remaining_.fill(1.0);
    for (int pass = 0; pass < 64; ++pass)
        for (int s = music::kStepsPerBar - 1; s >= 0; --s) {
            const int next = (s + 1) % music::kStepsPerBar;
            const double q =
                finite_in(harmony_.change_at[static_cast<std::size_t>(next)], 1.0, 0.0, 1.0);
            remaining_[static_cast<std::size_t>(s)] =
                std::min(1.0 + (1.0 - q) * remaining_[static_cast<std::size_t>(next)], 1.0e3);
        }
    reset();
}

void ChordChooser::reset() noexcept {
    belief_.fill(1.0 / kChords);
    step_ = 0;
    heard_ = false;
    expected_.reset();
    expected_next_.reset();
    recalled_next_.reset();
    mismatches_ = 0;
    last_heard_ = music::kRest;
    song_pcs_.fill(0.0);
    song_count_ = 0.0;
}

void ChordChooser::expect_next_bar(const std::optional<music::BarTokens>& tokens) noexcept {
    expected_next_ = tokens;
}

void ChordChooser::expect_next_chord(std::optional<music::Chord> chord) noexcept {
    recalled_next_ = model::valid_chord(chord);
}

void ChordChooser::anticipate(Belief& b, const std::optional<music::BarTokens>& bar,
                              int step) const noexcept {
    if (!bar || !(tuning_.recall_weight > 0.0))
        return;
    const int end = step < music::kStepsPerBar / 2 ? music::kStepsPerBar / 2 : music::kStepsPerBar;
    for (int s = step; s < end; ++s)
        emit(b, (*bar)[static_cast<std::size_t>(s)], recall_in_, recall_out_);
}

void ChordChooser::transition(Belief& b, int into_step, const model::ChordProbabilities* bar_prior,
                              std::optional<music::Chord> recalled) const noexcept {
    const double q = finite_in(
        harmony_.change_at[static_cast<std::size_t>(std::clamp(into_step, 0, 15))], 0.0, 0.0, 1.0);
    Belief next{};
    for (std::size_t c = 0; c < kChords; ++c) {
        next[c] += (1.0 - q) * b[c];
        for (std::size_t d = 0; d < kChords; ++d)
            next[d] += q * b[c] * harmony_.after[c][d];
    }
    if (into_step == 0 && bar_prior != nullptr && tuning_.model_weight > 0.0)
        for (std::size_t c = 0; c < kChords; ++c) {
            const double p = std::isfinite((*bar_prior)[c]) ? double((*bar_prior)[c]) : 0.0;
            next[c] *= std::pow(std::max(p, kProbabilityFloor), tuning_.model_weight);
        }
    if (into_step == 0 && recalled)
        next[static_cast<std::size_t>(music::index(*recalled))] *= tuning_.recall_chord_weight;
    normalise(next);
    b = next;
}

std::array<double, music::kChordCount> ChordChooser::emission(music::Token token,
                                                              bool held) const noexcept {
    return likelihood(token, held ? hold_in_ : emit_in_, held ? hold_out_ : emit_out_);
}

void ChordChooser::observe(Belief& b, music::Token token, bool held) const noexcept {
    emit(b, token, held ? hold_in_ : emit_in_, held ? hold_out_ : emit_out_);
}

void ChordChooser::enter(int step, const model::ChordProbabilities* bar_prior) noexcept {
    step_ = std::clamp(step, 0, music::kStepsPerBar - 1);
    transition(belief_, step_, bar_prior, step_ == 0 ? recalled_next_ : std::nullopt);
    heard_ = false;
    if (step_ == 0) {
        expected_ = expected_next_;
        expected_next_.reset();
        recalled_next_.reset();
        mismatches_ = 0;
    }
}

void ChordChooser::hear(music::Token token) noexcept {
    if (heard_ || token >= music::kTokenValues)
        return;
    heard_ = true;
    observe(belief_, token, token == last_heard_);
    last_heard_ = token;
    if (token != music::kRest) {
        song_pcs_[static_cast<std::size_t>(music::pitch_class(token))] += 1.0;
        song_count_ += 1.0;
    }
    if (expected_ && (*expected_)[static_cast<std::size_t>(step_)] != token &&
        ++mismatches_ > kRecallMismatches)
        expected_.reset();
}

model::ChordProbabilities ChordChooser::forecast(int ahead,
                                                 const model::ChordProbabilities* next_bar_prior,
                                                 music::Token also) const noexcept {
    Belief b = belief_;
    const int steps = std::clamp(ahead, 0, 4 * music::kStepsPerBar);
    for (int i = 1; i <= steps; ++i) {
        const int into = (step_ + i) % music::kStepsPerBar;
        const bool next_line = into == 0 && step_ + i == music::kStepsPerBar;
        transition(b, into, next_line ? next_bar_prior : nullptr,
                   next_line ? recalled_next_ : std::nullopt);
    }
    observe(b, also, false);
    // What the passage played before says is coming, where it is known.
    const int target = step_ + steps;
    if (target < music::kStepsPerBar)
        anticipate(b, expected_, heard_ && steps == 0 ? target + 1 : target);
    else if (target < 2 * music::kStepsPerBar)
        anticipate(b, expected_next_, target - music::kStepsPerBar);
    model::ChordProbabilities p{};
    for (std::size_t c = 0; c < kChords; ++c)
        p[c] = static_cast<float>(b[c]);
    return p;
}

std::array<double, music::kChordCount>
ChordChooser::expected_fit(const model::ChordProbabilities& p, int ahead) const noexcept {
    const double a = harmony_.chord_tone_share;
    // How likely each pitch class is among the chord tones, and among the other tones, of the
    // chord that sounds: evenly spread, or moved towards the song's histogram as it is heard and
    // as the choice looks further ahead.
    std::array<double, 12> w{};
    const double span = tuning_.song_horizon - tuning_.song_from;
    const double far = span > 0.0 ? std::clamp((double(ahead) - tuning_.song_from) / span, 0.0, 1.0)
                                  : (double(ahead) >= tuning_.song_from ? 1.0 : 0.0);
    const double eta = tuning_.song_prior > 0.0 && song_count_ > 0.0
                           ? far * song_count_ / (song_count_ + tuning_.song_prior)
                           : 0.0;
    for (std::size_t pc = 0; pc < 12; ++pc)
        w[pc] = (1.0 - eta) / 12.0 + (eta > 0.0 ? eta * song_pcs_[pc] / song_count_ : 0.0);
    const double lambda = ahead < tuning_.forecast_steps ? tuning_.consonance_weight : 0.0;
    std::array<double, kChords> fit{};
    for (std::size_t t = 0; t < kChords; ++t) {
        const unsigned tones = music::pitch_class_mask(music::kAllChords[t]);
        double in = 0.0;
        for (std::size_t pc = 0; pc < 12; ++pc)
            if ((tones >> pc) & 1U)
                in += w[pc];
        const double out = 1.0 - in;
        // The melody's pitch classes if t sounds.
        std::array<double, 12> melody{};
        for (std::size_t pc = 0; pc < 12; ++pc)
            melody[pc] = (tones >> pc) & 1U ? a * w[pc] / std::max(in, 1e-12)
                                            : (1.0 - a) * w[pc] / std::max(out, 1e-12);
        for (std::size_t c = 0; c < kChords; ++c) {
            const unsigned mask = music::pitch_class_mask(music::kAllChords[c]);
            double share = 0.0, consonance = 0.0;
            for (std::size_t pc = 0; pc < 12; ++pc) {
                if ((mask >> pc) & 1U)
                    share += melody[pc];
                consonance += melody[pc] * consonance_[c][pc];
            }
            fit[c] += double(p[t]) * (share + lambda * consonance);
        }
    }
    return fit;
}

music::Chord ChordChooser::choose(std::optional<music::Chord> sounding, int ahead,
                                  const model::ChordProbabilities* next_bar_prior,
                                  music::Token also) const noexcept {
    const model::ChordProbabilities p = forecast(ahead, next_bar_prior, also);
    const std::array<double, kChords> fit = expected_fit(p, ahead);
    const std::optional<music::Chord> keep = model::valid_chord(sounding);
    // A change goes to a credible chord only (the likeliest always is; with a forecast that is
    // not a distribution, every chord); ties go to the lower index (music::kAllChords' order).
    const double credible = tuning_.credible_share * double(*std::max_element(p.begin(), p.end()));
    std::size_t best = kChords;
    for (std::size_t c = 0; c < kChords; ++c)
        if ((double(p[c]) >= credible || !std::isfinite(credible)) &&
            (best == kChords || fit[c] > fit[best]))
            best = c;
    const int target =
        (step_ + std::clamp(ahead, 0, 4 * music::kStepsPerBar)) % music::kStepsPerBar;
    double margin = tuning_.change_cost / remaining_[static_cast<std::size_t>(target)];
    if (ahead >= tuning_.forecast_steps)
        margin *=
            1.0 - finite_in(harmony_.change_at[static_cast<std::size_t>(target)], 0.0, 0.0, 1.0);
    if (keep && fit[static_cast<std::size_t>(music::index(*keep))] + margin >= fit[best])
        return *keep;
    return music::kAllChords[best];
}

} // namespace duet::accompany
