#include "accompany/tempo_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace duet::accompany {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool whole(double beats) noexcept {
    return beats == std::floor(beats);
}

} // namespace

TempoTracker::TempoTracker(const TempoTrackerTuning& tuning) noexcept : tuning_(tuning) {}

void TempoTracker::start(double time, double prior_bpm, int beats_per_bar,
                         double position) noexcept {
    const double bpm =
        std::isfinite(prior_bpm) ? std::clamp(prior_bpm, tuning_.min_bpm, tuning_.max_bpm) : 90.0;
    started_ = std::isfinite(time);
    reference_beats_ = std::isfinite(position) ? position : 0.0;
    reference_time_ = started_ ? time : 0.0;
    period_ = 60.0 / bpm;
    const double range = std::max(1.0, tuning_.tempo_range);
    min_period_ = std::max(60.0 / tuning_.max_bpm, period_ / range);
    max_period_ = std::min(60.0 / tuning_.min_bpm, period_ * range);
    beats_per_bar_ = std::max(1, beats_per_bar);
    const double r = tuning_.onset_noise * tuning_.onset_noise;
    const double t_sd = tuning_.prior_uncertainty * period_;
    p_aa_ = r;
    p_at_ = 0.0;
    p_tt_ = t_sd * t_sd;
    used_ = 0;
    skipped_ = 0;
    recoveries_ = 0;
    holds_ = 0;
    next_ = 0;
    count_ = 0;
    if (started_)
        remember({reference_time_, reference_beats_, 0.0, false});
}

double TempoTracker::observe(double time) noexcept {
    if (!started_ || !std::isfinite(time)) {
        ++skipped_;
        return kNaN;
    }
    const double raw = reference_beats_ + (time - reference_time_) / period_;
    // Candidates: the two beats around the onset and the half beat between them.
    double position = kNaN;
    double best = 1.0; // |distance| / window; inside the window when <= 1
    const double below = std::floor(raw);
    for (const double candidate : {below, below + 0.5, below + 1.0}) {
        const double score = std::abs(raw - candidate) / window(candidate);
        if (score <= best) {
            best = score;
            position = candidate;
        }
    }
    if (position < reference_beats_)
        position = kNaN;

    const double r = tuning_.onset_noise * tuning_.onset_noise;
    if (const double held = held_bar_line(time, raw, position); !std::isnan(held)) {
        // A fermata: the onset is the bar line after the held note; the tempo resumes.
        reference_beats_ = held;
        reference_time_ = time;
        p_aa_ = r;
        p_at_ = 0.0;
        ++used_;
        ++holds_;
        remember({time, held, 0.0, false});
        return held;
    }
    if (std::isnan(position)) {
        // A fast note (a sixteenth, an ornament) between the grid positions is no sign of a
        // misjudged tempo; a slower one is.
        ++skipped_;
        const bool fast = count_ > 0 && (time - recent(0).time) < 0.3 * period_;
        remember({time, kNaN, fast ? 0.0 : tuning_.unexplained_cost, !fast});
        recover();
        return recent(0).position;
    }

    // Predict the reference forward to `position` (F = [[1, d], [0, 1]], Q grows with d).
    const double d = position - reference_beats_;
    const double q_phase = tuning_.phase_drift * tuning_.phase_drift * d;
    const double period_sd = tuning_.period_drift * period_;
    const double q_period = period_sd * period_sd * d;
    const double predicted = reference_time_ + d * period_;
    const double aa = p_aa_ + 2.0 * d * p_at_ + d * d * p_tt_ + q_phase;
    const double at = p_at_ + d * p_tt_;
    const double tt = p_tt_ + q_period;

    // Update with the observed time (H = [1, 0]).
    const double innovation = time - predicted;
    const double s = aa + r;
    const double gain_a = aa / s;
    const double gain_t = at / s;
    reference_time_ = predicted + gain_a * innovation;
    period_ = std::clamp(period_ + gain_t * innovation, min_period_, max_period_);
    p_aa_ = (1.0 - gain_a) * aa;
    p_at_ = (1.0 - gain_a) * at;
    p_tt_ = std::max(tt - gain_t * at, 1e-12);
    reference_beats_ = position;
    ++used_;
    // A half beat with no onset on the beat before is what a misjudged tempo looks like too (a
    // quarter note at 80 BPM is a dotted one at 110): it counts as a miss, at its cost.
    const double z2 = innovation * innovation / s;
    const bool offbeat = !whole(position) && !(d == 0.5);
    remember({time, position, z2 + placement_cost(position, d),
              offbeat || z2 > tuning_.miss_sd * tuning_.miss_sd});
    if (recent(0).miss)
        recover();
    return recent(0).position;
}

bool TempoTracker::recover() noexcept {
    // The newest onset missed; so must another of the last four.
    std::size_t first_miss = 0;
    int misses = 0;
    for (std::size_t age = 0; age < std::min<std::size_t>(4, count_); ++age)
        if (recent(age).miss) {
            ++misses;
            first_miss = age;
        }
    if (misses < 2)
        return false;
    // The anchor: the newest trusted onset before the misses.
    std::size_t anchor = first_miss + 1;
    while (anchor < count_ && (recent(anchor).miss || std::isnan(recent(anchor).position)))
        ++anchor;
    if (anchor >= count_ || anchor < 2)
        return false;
    double filter_cost = 0.0;
    for (std::size_t age = 0; age < anchor; ++age)
        filter_cost += recent(age).cost;

    Fit best, candidate;
    // The sixteenths and ornaments the filter skipped stay unexplained by a hypothesis too.
    int fast = 0;
    for (std::size_t age = 0; age < anchor; ++age)
        fast += std::isnan(recent(age).position) && !recent(age).miss ? 1 : 0;
    bool found = false;
    const int n = std::max(2, tuning_.hypotheses);
    const double span = std::log(std::max(1.0, tuning_.change_range));
    for (int k = 0; k < n; ++k) {
        const double period = period_ * std::exp(span * (2.0 * k / (n - 1) - 1.0));
        if (fit(anchor, period, candidate) && (!found || candidate.cost < best.cost)) {
            best = candidate;
            found = true;
        }
    }
    if (!found || best.unexplained > std::max(1, fast) ||
        !(best.cost + tuning_.switch_margin < filter_cost))
        return false;
    reference_beats_ = best.position;
    reference_time_ = best.time;
    period_ = best.period;
    p_aa_ = best.p_aa;
    p_at_ = best.p_at;
    p_tt_ = best.p_tt;
    for (std::size_t age = 0; age < anchor; ++age) {
        Onset& o = recent(age);
        o.position = best.positions[age];
        o.cost = 0.0;
        o.miss = false;
    }
    ++recoveries_;
    return true;
}

bool TempoTracker::fit(std::size_t anchor, double period, Fit& out) const noexcept {
    const Onset& a = recent(anchor);
    out.unexplained = 0;
    const double sigma2 = tuning_.onset_noise * tuning_.onset_noise;
    // Sums over the anchor and the onsets placed (x: position, y: time).
    double n = 1.0, sx = a.position, sy = a.time;
    double cost = 0.0;
    double previous = a.position;
    std::array<double, kHistory + 1> xs{}, ys{};
    std::size_t points = 0;
    xs[points] = a.position;
    ys[points++] = a.time;
    for (std::size_t age = anchor; age-- > 0;) {
        const Onset& o = recent(age);
        const double x = std::round(2.0 * (a.position + (o.time - a.time) / period)) / 2.0;
        if (!(x > previous)) {
            out.positions[age] = kNaN;
            cost += tuning_.unexplained_cost;
            ++out.unexplained;
            continue;
        }
        out.positions[age] = x;
        cost += placement_cost(x, x - previous);
        previous = x;
        n += 1.0;
        sx += x;
        sy += o.time;
        xs[points] = x;
        ys[points++] = o.time;
    }
    if (points < 3)
        return false;
    const double mx = sx / n, my = sy / n;
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t i = 0; i < points; ++i) {
        sxx += (xs[i] - mx) * (xs[i] - mx);
        sxy += (xs[i] - mx) * (ys[i] - my);
    }
    if (!(sxx > 0.0))
        return false;
    const double slope = sxy / sxx;
    if (!(slope >= min_period_ && slope <= max_period_))
        return false;
    double sse = 0.0;
    for (std::size_t i = 0; i < points; ++i) {
        const double e = ys[i] - (my + slope * (xs[i] - mx));
        sse += e * e;
    }
    const double change = std::log(slope / period_);
    out.cost = cost + sse / sigma2 + tuning_.tempo_change_cost * change * change;
    const double last = xs[points - 1];
    out.position = last;
    out.time = my + slope * (last - mx);
    out.period = slope;
    // The least-squares covariance of (time at `last`, period), kept from collapsing so that the
    // filter goes on following.
    const double floor_sd = 0.02 * slope;
    out.p_tt = std::max(sigma2 / sxx, floor_sd * floor_sd);
    out.p_aa = sigma2 * (1.0 / n + (last - mx) * (last - mx) / sxx);
    out.p_at = sigma2 * (last - mx) / sxx;
    return true;
}

double TempoTracker::held_bar_line(double time, double raw, double normal) const noexcept {
    if (count_ < 2)
        return kNaN;
    const Onset& last = recent(0);
    const Onset& before = recent(1);
    if (!(last.position == reference_beats_) || !whole(last.position))
        return kNaN;
    const double ioi = last.time - before.time;
    if (!(ioi >= 0.4 * period_) || time - last.time < tuning_.hold_ratio * ioi ||
        raw - reference_beats_ < 1.5)
        return kNaN;
    if (!std::isnan(normal) && bar_line(normal))
        return kNaN;
    const double bar = static_cast<double>(beats_per_bar_);
    const double line = bar * std::floor((raw - 0.5) / bar);
    if (!(line > reference_beats_) || line - reference_beats_ < ioi / period_ - 0.25)
        return kNaN;
    return line;
}

double TempoTracker::placement_cost(double position, double after) const noexcept {
    // The metrical prior: onsets on beats, an eighth after an onset on the beat, few beats empty.
    double cost = tuning_.empty_beat_cost * std::max(0.0, std::ceil(after - 1e-9) - 1.0);
    if (!whole(position))
        cost += after == 0.5 ? tuning_.half_beat_cost / 6.0 : tuning_.half_beat_cost;
    return cost;
}

void TempoTracker::remember(const Onset& onset) noexcept {
    history_[next_] = onset;
    next_ = (next_ + 1) % kHistory;
    count_ = std::min(count_ + 1, kHistory);
}

const TempoTracker::Onset& TempoTracker::recent(std::size_t age) const noexcept {
    return history_[(next_ + kHistory - 1 - age) % kHistory];
}

TempoTracker::Onset& TempoTracker::recent(std::size_t age) noexcept {
    return history_[(next_ + kHistory - 1 - age) % kHistory];
}

bool TempoTracker::bar_line(double position) const noexcept {
    const double bar = static_cast<double>(beats_per_bar_);
    return whole(position) && position - bar * std::floor(position / bar) == 0.0;
}

double TempoTracker::window(double position) const noexcept {
    if (!whole(position))
        return tuning_.half_beat_window;
    // Timing errors add up over long notes; over short ones the plain beat window holds.
    if (position - reference_beats_ < 2.0)
        return tuning_.beat_window;
    if (bar_line(position))
        return tuning_.downbeat_window;
    const double half = beats_per_bar_ / 2;
    if (beats_per_bar_ % 2 == 0 && beats_per_bar_ >= 4 &&
        position - half * std::floor(position / half) == 0.0)
        return tuning_.strong_beat_window;
    return tuning_.beat_window;
}

void TempoTracker::shift(double beats) noexcept {
    if (!std::isfinite(beats))
        return;
    reference_beats_ += beats;
    for (std::size_t age = 0; age < count_; ++age)
        recent(age).position += beats;
}

double TempoTracker::time_of(double beats) const noexcept {
    return reference_time_ + (beats - reference_beats_) * period_;
}

double TempoTracker::position_at(double time) const noexcept {
    return reference_beats_ + (time - reference_time_) / period_;
}

double TempoTracker::phase_sd() const noexcept {
    return std::sqrt(std::max(p_aa_, 0.0));
}

} // namespace duet::accompany
