#include "metrics/analyzer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace duet::metrics {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kHuman = 0;
constexpr int kPartner = 1;

int index_of(Voice voice) noexcept {
    return voice == Voice::human ? kHuman : kPartner;
}

template <typename Number>
[[noreturn]] void reject(const std::string& field, Number value, const std::string& rule) {
    throw std::invalid_argument("AnalyzerConfig::" + field + " = " + std::to_string(value) + ": " +
                                rule);
}

/// a − b, or the reason the first missing operand is missing.
Metric difference(const Metric& a, const Metric& b) noexcept {
    if (!a)
        return a;
    if (!b)
        return b;
    return Metric::of(a.value_or(0.0) - b.value_or(0.0));
}
} // namespace

AnalyzerConfig Analyzer::validated(AnalyzerConfig config) {
    const double half_bar = config.grid.shortest_bar() / 2.0;
    const double tolerance = config.heavy_beat_tolerance;
    if (!(tolerance >= 0.0 && tolerance < half_bar))
        reject("heavy_beat_tolerance", tolerance,
               "must be >= 0 and below half the shortest bar (" + std::to_string(half_bar) + " s)");
    if (!(config.chord_spread >= 0.0 && config.chord_spread <= kMaxTime))
        reject("chord_spread", config.chord_spread, "must be a time >= 0");
    if (!(config.match_window >= 0.0 && config.match_window <= kMaxTime))
        reject("match_window", config.match_window, "must be a time >= 0");
    const double width = config.entropy_bin_width;
    if (!(width > 0.0 && std::isfinite(width)) ||
        2.0 * std::floor(config.match_window / width) + 2.0 > 1'000'000.0)
        reject("entropy_bin_width", width,
               "must be > 0 and split the match window into at most 1,000,000 bins");
    if (!(config.phase_sample_step >= 1e-6 && config.phase_sample_step <= kMaxTime))
        reject("phase_sample_step", config.phase_sample_step, "must be a time >= 1e-6 s");
    if (config.bar_capacity < 1 || config.bar_capacity > 10'000'000)
        reject("bar_capacity", config.bar_capacity, "must be 1..10,000,000");
    if (config.keystroke_capacity < 1 || config.keystroke_capacity > 100'000'000)
        reject("keystroke_capacity", config.keystroke_capacity, "must be 1..100,000,000");
    return config;
}

Analyzer::Analyzer(AnalyzerConfig config)
    : config_(validated(std::move(config))), bars_(config_.bar_capacity),
      matcher_(config_.match_window, config_.keystroke_capacity),
      histogram_(config_.entropy_bin_width, config_.match_window), now_(-kInfinity) {
    for (VoiceState& voice : voices_)
        voice.keystrokes.reserve(config_.keystroke_capacity);
}

void Analyzer::reset() noexcept {
    std::fill(bars_.begin(), bars_.end(), BarState{});
    for (VoiceState& voice : voices_) {
        voice.keystrokes.clear();
        voice.last_keystroke = 0.0;
        voice.any_keystroke = false;
        voice.last_found = 0;
        voice.phase_bar = 0;
        voice.phase_scan = 1;
    }
    matcher_.clear();
    histogram_.clear();
    histogrammed_ = 0;
    all_samples_ = PhaseLockingSum{};
    last_sampled_bar_ = 0;
    frontier_ = 0.0;
    sampling_ = false;
    now_ = -kInfinity;
    anchored_ = false;
    anchor_ = 0.0;
    lines_placed_ = 0;
    progressions_seen_ = 0;
    last_anchor_ = 0.0;
    last_anchor_bar_ = 0;
    finished_ = false;
    reached_ = reached_uncapped_ = closed_ = measured_ = 0;
    missing_[0] = missing_[1] = 0;
    gap_mean_ = gap_m2_ = gap_abs_sum_ = 0.0;
    rejected_ = 0;
    past_capacity_[0] = past_capacity_[1] = 0;
}

// ---- feeding --------------------------------------------------------------------------------

void Analyzer::add_onset(Voice voice, double time) noexcept {
    if (finished_ || !(std::abs(time) <= kMaxTime) || time < now_) {
        ++rejected_;
        return;
    }
    const int v = index_of(voice);
    VoiceState& state = voices_[v];
    const bool joins_chord =
        state.any_keystroke && time - state.last_keystroke <= config_.chord_spread;
    if (!joins_chord) {
        state.last_keystroke = time;
        state.any_keystroke = true;
        if (state.keystrokes.size() < config_.keystroke_capacity)
            note_keystroke(v, time);
        else
            ++past_capacity_[v];
    }
    advance(time);
}

void Analyzer::advance(double now) noexcept {
    if (!(now >= now_))
        return;
    now_ = now;
    close_bars();
    matcher_.update(voices_[kHuman].keystrokes, voices_[kPartner].keystrokes, now_);
    const auto matches = matcher_.matches();
    for (; histogrammed_ < matches.size(); ++histogrammed_)
        histogram_.add(matches[histogrammed_].deviation);
    sample_phases();
}

void Analyzer::finish() noexcept {
    advance(kInfinity);
    finished_ = true;
}

void Analyzer::note_keystroke(int voice, double time) noexcept {
    voices_[voice].keystrokes.push_back(time); // within the reserved capacity
    if (config_.grid.anchored_by_human() && !anchored_) {
        if (voice == kPartner)
            return; // placed once the human's first keystroke fixes the grid
        anchored_ = true;
        anchor_ = time;
        if (config_.grid.follows_human())
            place_line(time);
        // A partner keystroke just before the human's first one can be bar 1's heavy beat.
        const auto& partner = voices_[kPartner].keystrokes;
        auto first_in_window = partner.end();
        for (auto it = partner.end();
             it != partner.begin() && *(it - 1) >= time - config_.heavy_beat_tolerance;)
            first_in_window = --it;
        if (first_in_window != partner.end())
            mark_heavy_beat(kPartner, *first_in_window);
    }
    place_lines_until(time);
    mark_heavy_beat(voice, time);
    note_reached(time);
}

// ---- the grid -------------------------------------------------------------------------------

double Analyzer::line_of(std::size_t number) const noexcept {
    if (!config_.grid.follows_human())
        return config_.grid.line(number, anchor_);
    if (number <= lines_placed_)
        return bars_[number - 1].line;
    // Not placed yet: where the current bar length would put it.
    const double last = lines_placed_ > 0 ? bars_[lines_placed_ - 1].line : anchor_;
    const std::size_t from = std::max<std::size_t>(lines_placed_, 1);
    return last + static_cast<double>(number - from) * followed_bar();
}

double Analyzer::followed_bar() const noexcept {
    const double written = config_.grid.bar_duration();
    const std::size_t known = std::min(progressions_seen_, kFollowedProgressions);
    double bar = written;
    if (known > 0) {
        double sorted[kFollowedProgressions];
        std::copy_n(progressions_, known, sorted);
        std::sort(sorted, sorted + known);
        bar =
            known % 2 == 1 ? sorted[known / 2] : 0.5 * (sorted[known / 2 - 1] + sorted[known / 2]);
    }
    return std::clamp(bar, kShortestFollowedBar * written, kLongestFollowedBar * written);
}

void Analyzer::place_line(double line) noexcept {
    if (lines_placed_ < config_.bar_capacity)
        bars_[lines_placed_++].line = line;
}

void Analyzer::place_lines_until(double time) noexcept {
    if (!config_.grid.follows_human() || lines_placed_ == 0)
        return;
    const double tolerance = config_.heavy_beat_tolerance;
    const auto& human = voices_[kHuman].keystrokes;
    // Each bar whose window has closed places the next line, a bar after the human's keystroke
    // nearest its own line (a grace note or an anticipation just before the downbeat does not
    // drag the grid), or after its own line where the human did not play near it.
    while (lines_placed_ < config_.bar_capacity &&
           bars_[lines_placed_ - 1].line + tolerance < time) {
        const std::size_t number = lines_placed_;
        const double line = bars_[number - 1].line;
        double anchor = line;
        bool found = false;
        for (auto it = std::lower_bound(human.begin(), human.end(), line - tolerance);
             it != human.end() && *it <= line + tolerance; ++it)
            if (!found || std::abs(*it - line) < std::abs(anchor - line)) {
                anchor = *it;
                found = true;
            }
        if (found) {
            if (last_anchor_bar_ >= 1) {
                progressions_[progressions_seen_ % kFollowedProgressions] =
                    (anchor - last_anchor_) / static_cast<double>(number - last_anchor_bar_);
                ++progressions_seen_;
            }
            last_anchor_ = anchor;
            last_anchor_bar_ = number;
        }
        // Windows never overlap, however early the human struck.
        place_line(std::max(anchor + followed_bar(), line + 2.0 * tolerance));
    }
}

std::size_t Analyzer::bar_at(double time) const noexcept {
    const double tolerance = config_.heavy_beat_tolerance;
    if (config_.grid.follows_human()) {
        const auto placed = std::span(bars_).first(lines_placed_);
        const auto it = std::partition_point(placed.begin(), placed.end(), [&](const BarState& b) {
            return b.line < time - tolerance;
        });
        if (it == placed.end() || it->line > time + tolerance)
            return 0;
        return static_cast<std::size_t>(it - placed.begin()) + 1;
    }
    if (config_.grid.is_tempo()) {
        const double nearest = std::round((time - anchor_) / config_.grid.bar_duration());
        if (nearest < 0.0)
            return 0;
        const auto number = static_cast<std::size_t>(nearest) + 1;
        return std::abs(time - line_of(number)) <= tolerance ? number : 0;
    }
    const auto lines = config_.grid.lines();
    const auto it = std::lower_bound(lines.begin(), lines.end(), time - tolerance);
    if (it == lines.end() || *it > time + tolerance)
        return 0;
    return static_cast<std::size_t>(it - lines.begin()) + 1;
}

void Analyzer::mark_heavy_beat(int voice, double time) noexcept {
    const std::size_t number = bar_at(time);
    if (number == 0 || number > config_.bar_capacity)
        return; // outside every window, or past the capacity (counted by note_reached)
    BarState& bar = bars_[number - 1];
    if (bar.found[voice])
        return; // the first keystroke in the window is the heavy beat
    bar.found[voice] = true;
    bar.beat[voice] = time;
    voices_[voice].last_found = number;
}

void Analyzer::note_reached(double time) noexcept {
    if (config_.grid.anchored_by_human() && !anchored_)
        return;
    const double tolerance = config_.heavy_beat_tolerance;
    std::size_t reached = 0;
    if (config_.grid.follows_human()) {
        // Only the last placed line can lie ahead of the time (place_lines_until).
        reached = lines_placed_;
        if (reached > 0 && bars_[reached - 1].line - tolerance > time)
            --reached;
        if (reached == config_.bar_capacity) {
            // Past the capacity no line is placed: count the bars at the current bar length.
            const double beyond =
                std::floor((time - bars_[reached - 1].line + tolerance) / followed_bar());
            if (beyond >= 1.0)
                reached +=
                    static_cast<std::size_t>(std::min(beyond, static_cast<double>(kMaxTime)));
        }
    } else if (config_.grid.is_tempo()) {
        const double bars =
            std::floor((time - anchor_ + tolerance) / config_.grid.bar_duration()) + 1.0;
        reached = bars < 1.0 ? 0 : static_cast<std::size_t>(bars);
    } else {
        const auto lines = config_.grid.lines();
        reached = static_cast<std::size_t>(
            std::upper_bound(lines.begin(), lines.end(), time + tolerance) - lines.begin());
    }
    reached_uncapped_ = std::max(reached_uncapped_, reached);
    reached_ = std::min(reached_uncapped_, config_.bar_capacity);
}

void Analyzer::close_bars() noexcept {
    while (closed_ < reached_ && line_of(closed_ + 1) + config_.heavy_beat_tolerance < now_) {
        const BarState& bar = bars_[closed_];
        if (bar.found[kHuman] && bar.found[kPartner]) {
            const double gap = bar.beat[kHuman] - bar.beat[kPartner];
            ++measured_;
            const double delta = gap - gap_mean_;
            gap_mean_ += delta / static_cast<double>(measured_);
            gap_m2_ += delta * (gap - gap_mean_);
            gap_abs_sum_ += std::abs(gap);
        }
        for (int v : {kHuman, kPartner})
            if (!bar.found[v])
                ++missing_[v];
        ++closed_;
    }
}

// ---- phases ---------------------------------------------------------------------------------

Analyzer::Stretch Analyzer::stretch_at(int voice, double time) noexcept {
    VoiceState& state = voices_[voice];
    while (state.phase_scan <= state.last_found) {
        const BarState& bar = bars_[state.phase_scan - 1];
        if (bar.found[voice] && bar.beat[voice] > time)
            break;
        if (bar.found[voice])
            state.phase_bar = state.phase_scan;
        ++state.phase_scan; // a bar before last_found without a beat is missing for good
    }
    const bool next_known = state.phase_scan <= state.last_found;
    const double next = next_known ? bars_[state.phase_scan - 1].beat[voice] : kInfinity;
    const bool defined =
        state.phase_bar >= 1 && state.phase_scan == state.phase_bar + 1 && next_known;
    return {defined, next};
}

void Analyzer::sample_phases() noexcept {
    const std::size_t last_human = voices_[kHuman].last_found;
    const std::size_t last_partner = voices_[kPartner].last_found;
    if (last_human == 0 || last_partner == 0)
        return;
    if (!sampling_) {
        frontier_ = line_of(1) - config_.heavy_beat_tolerance;
        sampling_ = true;
    }
    // Every phase before `ready` is known: the heavy beats up to each voice's last one are final.
    const double ready =
        std::min(bars_[last_human - 1].beat[kHuman], bars_[last_partner - 1].beat[kPartner]);
    while (frontier_ < ready) {
        const Stretch human = stretch_at(kHuman, frontier_);
        const Stretch partner = stretch_at(kPartner, frontier_);
        if (human.defined && partner.defined) {
            const double end = std::min(human.until, partner.until);
            add_samples(frontier_, end);
            frontier_ = end;
        } else {
            double jump = frontier_;
            if (!human.defined)
                jump = std::max(jump, human.until);
            if (!partner.defined)
                jump = std::max(jump, partner.until);
            frontier_ = std::min(jump, ready);
        }
    }
}

void Analyzer::add_samples(double from, double to) noexcept {
    const double origin = line_of(1) - config_.heavy_beat_tolerance;
    const double step = config_.phase_sample_step;
    const double first = std::ceil((from - origin) / step);
    const double end = std::ceil((to - origin) / step);
    if (!(end > first))
        return;
    const std::size_t h = voices_[kHuman].phase_bar;
    const std::size_t p = voices_[kPartner].phase_bar;
    const double h_start = bars_[h - 1].beat[kHuman];
    const double h_length = bars_[h].beat[kHuman] - h_start;
    const double p_start = bars_[p - 1].beat[kPartner];
    const double p_length = bars_[p].beat[kPartner] - p_start;
    const double t = origin + first * step;
    // φH − φR = 2π(h − 1 + (t − h_start)/h_length) − 2π(p − 1 + (t − p_start)/p_length); the
    // whole bars drop out modulo 2π.
    const double difference =
        wrap_phase(kTwoPi * ((t - h_start) / h_length - (t - p_start) / p_length));
    const double increment = kTwoPi * step * (1.0 / h_length - 1.0 / p_length);
    const auto count = static_cast<std::size_t>(end - first);

    for (std::size_t b = last_sampled_bar_ + 1; b < h; ++b)
        bars_[b - 1].running = all_samples_; // bars without samples of their own
    bars_[h - 1].samples.add_run(difference, increment, count);
    all_samples_.add_run(difference, increment, count);
    bars_[h - 1].running = all_samples_;
    last_sampled_bar_ = std::max(last_sampled_bar_, h);
}

bool Analyzer::partner_found(std::size_t number) const noexcept {
    return number >= 1 && number <= reached_ && bars_[number - 1].found[kPartner];
}

Metric Analyzer::phase_difference_at_human_beat(std::size_t number) const noexcept {
    const double t = bars_[number - 1].beat[kHuman];
    const std::size_t c =
        partner_found(number) && bars_[number - 1].beat[kPartner] <= t ? number : number - 1;
    const auto undefined = Metric::unavailable(Reason::partner_phase_undefined);
    if (!partner_found(c))
        return undefined;
    if (!partner_found(c + 1)) {
        const bool settled = finished_ || c + 1 <= closed_ ||
                             c + 1 > std::min(config_.bar_capacity, config_.grid.bar_limit());
        return settled ? undefined : Metric::unavailable(Reason::not_yet_known);
    }
    const double start = bars_[c - 1].beat[kPartner];
    const double fraction = (t - start) / (bars_[c].beat[kPartner] - start);
    // φH(t) = 2π(number − 1), φR(t) = 2π(c − 1 + fraction).
    return Metric::of(wrap_phase(kTwoPi * (static_cast<double>(number - c) - fraction)));
}

// ---- queries --------------------------------------------------------------------------------

BarResult Analyzer::bar(std::size_t number) const noexcept {
    BarResult result;
    result.number = number;
    const auto all = [&result](Reason reason) {
        const Metric m = Metric::unavailable(reason);
        result.human_beat = result.partner_beat = result.time_gap = m;
        result.human_progression = result.partner_progression = m;
        result.progression_difference = result.phase_difference = m;
        result.phase_locking = result.running_phase_locking = m;
        return result;
    };
    if (number == 0)
        return all(Reason::not_yet_known);
    if (number > config_.grid.bar_limit())
        return all(Reason::beyond_grid);
    if (!config_.grid.anchored_by_human() || anchored_)
        result.line = line_of(number);
    if (number > config_.bar_capacity)
        return all(Reason::past_capacity);
    if (number > reached_)
        return all(Reason::not_yet_known);

    result.complete = number <= closed_;
    const BarState& bar = bars_[number - 1];
    const auto beat = [&](int v) {
        if (bar.found[v])
            return Metric::of(bar.beat[v]);
        if (!result.complete)
            return Metric::unavailable(Reason::not_yet_known);
        return Metric::unavailable(v == kHuman ? Reason::human_beat_missing
                                               : Reason::partner_beat_missing);
    };
    const auto progression = [&](int v, const Metric& this_beat) {
        if (number == 1)
            return Metric::unavailable(Reason::first_bar);
        if (!this_beat)
            return this_beat;
        const BarState& previous = bars_[number - 2];
        if (!previous.found[v])
            return Metric::unavailable(Reason::previous_beat_missing);
        return Metric::of(bar.beat[v] - previous.beat[v]);
    };
    result.human_beat = beat(kHuman);
    result.partner_beat = beat(kPartner);
    result.time_gap = difference(result.human_beat, result.partner_beat);
    result.human_progression = progression(kHuman, result.human_beat);
    result.partner_progression = progression(kPartner, result.partner_beat);
    result.progression_difference =
        difference(result.human_progression, result.partner_progression);
    result.phase_difference =
        result.human_beat ? phase_difference_at_human_beat(number) : result.human_beat;

    const bool next_complete = finished_ || number + 1 <= closed_;
    if (bar.samples.count() > 0)
        result.phase_locking = bar.samples.value();
    else
        result.phase_locking =
            Metric::unavailable(next_complete ? Reason::no_phase_samples : Reason::not_yet_known);
    result.running_phase_locking =
        number <= last_sampled_bar_ ? bar.running.value() : all_samples_.value();
    return result;
}

Metric Analyzer::absent(Reason specific) const noexcept {
    if (voices_[kHuman].keystrokes.empty())
        return Metric::unavailable(Reason::no_human_keystrokes);
    if (voices_[kPartner].keystrokes.empty())
        return Metric::unavailable(Reason::no_partner_keystrokes);
    return Metric::unavailable(specific);
}

Summary Analyzer::summary() const noexcept {
    Summary s;
    s.bars = reached_;
    s.bars_complete = closed_;
    s.bars_measured = measured_;
    s.human_beats_missing = missing_[kHuman];
    s.partner_beats_missing = missing_[kPartner];
    const auto measured = static_cast<double>(measured_);
    if (measured_ == 0) {
        s.mean_time_gap = s.time_gap_sd = s.mean_abs_time_gap = absent(Reason::no_measured_bars);
    } else {
        s.mean_time_gap = Metric::of(gap_mean_);
        s.mean_abs_time_gap = Metric::of(gap_abs_sum_ / measured);
        s.time_gap_sd = measured_ < 2 ? Metric::unavailable(Reason::too_few_bars)
                                      : Metric::of(std::sqrt(gap_m2_ / (measured - 1.0)));
    }
    s.phase_samples = all_samples_.count();
    s.phase_locking = s.phase_samples > 0 ? all_samples_.value() : absent(Reason::no_phase_samples);

    const auto matches = matcher_.matches();
    s.matches = matches.size();
    if (matches.empty()) {
        s.mae = s.sae = s.entropy = absent(Reason::no_matched_keystrokes);
    } else {
        const double sae = matches.back().running_sae;
        s.sae = Metric::of(sae);
        s.mae = Metric::of(sae / static_cast<double>(matches.size()));
        s.entropy = histogram_.entropy();
    }
    s.human_keystrokes = voices_[kHuman].keystrokes.size();
    s.partner_keystrokes = voices_[kPartner].keystrokes.size();
    s.partner_unmatched = matcher_.unmatched_partner();
    s.human_unmatched = s.human_keystrokes - s.matches;
    s.onsets_rejected = rejected_;
    s.keystrokes_past_capacity = past_capacity_[kHuman] + past_capacity_[kPartner];
    s.bars_past_capacity = reached_uncapped_ - reached_;
    return s;
}

std::span<const double> Analyzer::keystrokes(Voice voice) const noexcept {
    return voices_[index_of(voice)].keystrokes;
}

Metric Analyzer::first_line() const noexcept {
    if (!config_.grid.anchored_by_human())
        return Metric::of(config_.grid.lines().front());
    if (anchored_)
        return Metric::of(anchor_);
    return Metric::unavailable(finished_ ? Reason::no_human_keystrokes : Reason::not_yet_known);
}

} // namespace duet::metrics
