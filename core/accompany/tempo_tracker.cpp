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
    prior_period_ = period_;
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
    revisions_ = 0;
    fork_.active = false;
    next_ = 0;
    count_ = 0;
    if (started_)
        remember({reference_time_, reference_beats_, 0.0, false});
}

double TempoTracker::place(double raw) const noexcept {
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
    // After a long note (two beats or more) the metrical prior decides: an onset inside a strong
    // beat's widened window is on that beat, however near a half beat beside it lies (the drift
    // the long note hid puts it anywhere in the window; a syncopation after a long note is rare).
    if (raw - reference_beats_ >= 2.0) {
        double strongest = 1.0;
        for (const double candidate : {below, below + 1.0}) {
            const double w = window(candidate);
            const double score = std::abs(raw - candidate) / w;
            if (w > tuning_.beat_window && score <= strongest) {
                strongest = score;
                position = candidate;
            }
        }
    }
    return position < reference_beats_ ? kNaN : position;
}

double TempoTracker::alternative(double raw, double position) const noexcept {
    // The grid position nearest the onset other than the one it was placed on, when the onset
    // came a long note after the reference and lies nearly as close to it.
    if (!(raw - reference_beats_ >= tuning_.fork_after))
        return kNaN;
    double other = kNaN;
    const double below = std::floor(raw);
    for (const double candidate : {below, below + 0.5, below + 1.0})
        if (candidate != position && candidate > reference_beats_ &&
            (std::isnan(other) || std::abs(raw - candidate) < std::abs(raw - other)))
            other = candidate;
    if (std::isnan(other) || std::abs(raw - other) > tuning_.fork_distance)
        return kNaN;
    return other;
}

double TempoTracker::update(double position, double time) noexcept {
    // Predict the reference forward to `position` (F = [[1, d], [0, 1]], Q grows with d).
    const double r = tuning_.onset_noise * tuning_.onset_noise;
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
    return innovation * innovation / s;
}

TempoTracker::Filter TempoTracker::state() const noexcept {
    return {reference_beats_, reference_time_, period_, p_aa_, p_at_, p_tt_};
}

void TempoTracker::set_state(const Filter& f) noexcept {
    reference_beats_ = f.beats;
    reference_time_ = f.time;
    period_ = f.period;
    p_aa_ = f.p_aa;
    p_at_ = f.p_at;
    p_tt_ = f.p_tt;
}

bool TempoTracker::follow_alternative(double time, double filter_cost) noexcept {
    // The other placement's filter takes the same onset; after fork_onsets of them the cheaper
    // account of all of them wins.
    const Filter kept = state();
    set_state(fork_.filter);
    const double raw = reference_beats_ + (time - reference_time_) / period_;
    const double position = place(raw);
    double cost = tuning_.unexplained_cost;
    if (!std::isnan(position)) {
        const double d = position - reference_beats_;
        cost = update(position, time) + placement_cost(position, d);
    }
    fork_.filter = state();
    set_state(kept);
    fork_.positions[fork_.onsets] = position;
    fork_.cost += cost;
    fork_.filter_cost += filter_cost;
    if (++fork_.onsets < std::min(tuning_.fork_onsets, static_cast<int>(kHistory) - 1) + 1)
        return false;
    fork_.active = false;
    if (!(fork_.cost + tuning_.fork_margin < fork_.filter_cost))
        return false;
    set_state(fork_.filter);
    for (int k = 0; k < fork_.onsets; ++k) {
        Onset& o = recent(static_cast<std::size_t>(fork_.onsets - 1 - k));
        o.position = fork_.positions[static_cast<std::size_t>(k)];
        o.cost = 0.0;
        o.miss = false;
    }
    ++revisions_;
    return true;
}

double TempoTracker::observe(double time) noexcept {
    if (!started_ || !std::isfinite(time)) {
        ++skipped_;
        return kNaN;
    }
    const double raw = reference_beats_ + (time - reference_time_) / period_;
    double position = place(raw);

    const double r = tuning_.onset_noise * tuning_.onset_noise;
    if (const double held = held_bar_line(time, raw, position); !std::isnan(held)) {
        // A fermata: the onset is the bar line after the held note; the tempo resumes.
        fork_.active = false;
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
        if (fork_.active)
            follow_alternative(time, recent(0).cost);
        if (recover())
            fork_.active = false;
        return recent(0).position;
    }

    // An ambiguous placement after a long note: the other one is followed too (below).
    const double other = alternative(raw, position);
    const double d = position - reference_beats_;
    const bool strong = window(position) > tuning_.beat_window; // a long note's strong beat
    Filter forked{};
    double forked_cost = 0.0;
    if (!std::isnan(other)) {
        const Filter before = state();
        forked_cost = update(other, time) + placement_cost(other, other - before.beats);
        forked = state();
        set_state(before);
    }
    const double z2 = update(position, time);
    ++used_;
    // A half beat with no onset on the beat before is what a misjudged tempo looks like too (a
    // quarter note at 80 BPM is a dotted one at 110): it counts as a miss, at its cost.
    const bool offbeat = !whole(position) && !(d == 0.5);
    // After a long note the onset lands on a strong beat (the metrical prior the widened windows
    // stand for): placed there, its timing error is the drift the long note hid, not a miss.
    const bool after_long = d >= 2.0 && strong;
    remember({time, position, z2 + placement_cost(position, d),
              offbeat || (!after_long && z2 > tuning_.miss_sd * tuning_.miss_sd)});
    const bool revised = fork_.active && follow_alternative(time, recent(0).cost);
    if (!std::isnan(other) && !revised && !fork_.active) {
        fork_.active = true;
        fork_.filter = forked;
        fork_.positions[0] = other;
        fork_.cost = forked_cost;
        fork_.filter_cost = recent(0).cost;
        fork_.onsets = 1;
    }
    if (recent(0).miss && recover())
        fork_.active = false;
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
    // Nor is it a change of tempo unless it beats the same tempo re-fitted by as much: the
    // filter cannot place a syncopation, the hypotheses can.
    Fit same;
    if (fit(anchor, period_, same) && !(best.cost + tuning_.switch_margin < same.cost))
        return false;
    set_state({best.position, best.time, best.period, best.p_aa, best.p_at, best.p_tt});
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
        const double raw = a.position + (o.time - a.time) / period;
        double x = std::round(2.0 * raw) / 2.0;
        // Or a sixteenth (a syncopation), when that is cheaper at its cost.
        double sixteenth = 0.0;
        const double xq = std::round(4.0 * raw) / 4.0;
        const double eh = (raw - x) * period, eq = (raw - xq) * period;
        if (xq != x && xq > previous &&
            eq * eq / sigma2 + tuning_.sixteenth_cost < eh * eh / sigma2) {
            x = xq;
            sixteenth = tuning_.sixteenth_cost;
        }
        if (!(x > previous)) {
            out.positions[age] = kNaN;
            cost += tuning_.unexplained_cost;
            ++out.unexplained;
            continue;
        }
        out.positions[age] = x;
        cost += sixteenth > 0.0 ? sixteenth : placement_cost(x, x - previous);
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
    const double from_prior = std::log(slope / prior_period_);
    out.cost = cost + sse / sigma2 + tuning_.tempo_change_cost * change * change +
               tuning_.tempo_prior_cost * from_prior * from_prior;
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
    // A fermata interrupts a steady pulse: the two notes before the held one last alike. After
    // an uneven rhythm a note held over the bar line is the tie of a syncopation (pop melodies).
    if (count_ < 3 || std::abs((before.time - recent(2).time) - ioi) > tuning_.hold_pulse * ioi)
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
    const double elapsed = position - reference_beats_;
    if (elapsed < 2.0)
        return tuning_.beat_window;
    // The tempo's error adds up over the note: past long_note_beats the strong windows grow with
    // it.
    const double growth = std::max(1.0, elapsed / tuning_.long_note_beats);
    if (bar_line(position))
        return tuning_.downbeat_window * growth;
    const double half = beats_per_bar_ / 2;
    if (beats_per_bar_ % 2 == 0 && beats_per_bar_ >= 4 &&
        position - half * std::floor(position / half) == 0.0)
        return tuning_.strong_beat_window * growth;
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
