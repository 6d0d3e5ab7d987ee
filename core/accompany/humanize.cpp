#include "accompany/humanize.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace duet::accompany {

namespace {

void check(const HumanizeOptions& o) {
    if (!(o.drift >= 0.0 && o.drift < 0.9))
        throw std::invalid_argument("humanize: the drift must be in [0, 0.9)");
    if (!(o.accelerate_by > -0.9) || !std::isfinite(o.accelerate_by))
        throw std::invalid_argument("humanize: the acceleration must be above -0.9");
    if (!(o.jitter >= 0.0) || !std::isfinite(o.jitter))
        throw std::invalid_argument("humanize: the jitter must not be negative");
    if (!(o.bpm > 0.0) || !std::isfinite(o.bpm) || o.beats_per_bar < 1)
        throw std::invalid_argument("humanize: the tempo and meter must be positive");
    if (!(o.rubato >= 0.0 && o.rubato < 0.5) || !(o.rubato_period_bars > 0.0))
        throw std::invalid_argument(
            "humanize: the rubato must be in [0, 0.5), its period positive");
    if (!(o.fermata_hold >= 1.0) || !std::isfinite(o.fermata_hold) ||
        !std::isfinite(o.fermata_at_bar))
        throw std::invalid_argument("humanize: a fermata holds its note at least as written");
    if (!(o.drift_period_bars > 0.0))
        throw std::invalid_argument("humanize: the drift period must be positive");
}

double rate(double s, const HumanizeOptions& o) {
    const double bar = o.beats_per_bar * 60.0 / o.bpm;
    double r = 1.0 + o.drift * std::sin(2.0 * std::numbers::pi * s / (o.drift_period_bars * bar));
    r *= 1.0 + o.rubato * std::sin(2.0 * std::numbers::pi * s / (o.rubato_period_bars * bar));
    if (o.accelerate_at_bar >= 1.0 && s >= (o.accelerate_at_bar - 1.0) * bar)
        r *= 1.0 + o.accelerate_by;
    return r;
}

/// ∫ du / r(u) from `from` to `to` (to >= from), by the midpoint rule in steps of at most 1 ms:
/// exact to well under a microsecond here.
double integral(double from, double to, const HumanizeOptions& options) {
    const int n = std::max(1, static_cast<int>(std::ceil((to - from) / 0.001)));
    const double h = (to - from) / n;
    double t = 0.0;
    for (int i = 0; i < n; ++i)
        t += h / rate(from + (i + 0.5) * h, options);
    return t;
}

/// performed_time() at many score times, integrated once from 0 past each in turn (a melody's
/// notes: linear in its length, where one integral per note is quadratic).
class PerformedTimes {
public:
    PerformedTimes(std::vector<double> times, const HumanizeOptions& options) {
        std::sort(times.begin(), times.end());
        times.erase(std::unique(times.begin(), times.end()), times.end());
        double s = 0.0, t = 0.0;
        for (const double at : times) {
            if (at <= 0.0) {
                known_.emplace_back(at, at);
                continue;
            }
            t += integral(s, at, options);
            s = at;
            known_.emplace_back(at, t);
        }
    }
    double at(double s) const {
        const auto found = std::lower_bound(
            known_.begin(), known_.end(), s,
            [](const std::pair<double, double>& k, double v) { return k.first < v; });
        return found->second; // every time asked for was given to the constructor
    }

private:
    std::vector<std::pair<double, double>> known_; ///< (score time, performed time), sorted
};

} // namespace

double performed_time(double s, const HumanizeOptions& options) {
    check(options);
    if (s <= 0.0)
        return s;
    return integral(0.0, s, options);
}

std::vector<midi::Note> humanize(const std::vector<midi::Note>& notes,
                                 const HumanizeOptions& options) {
    check(options);
    if (notes.empty())
        return {};
    double first = notes.front().on;
    for (const auto& n : notes)
        first = std::min(first, n.on);
    // The fermata's note: the first to start at or after its score position.
    const double bar = options.beats_per_bar * 60.0 / options.bpm;
    const double fermata_at = (options.fermata_at_bar - 1.0) * bar - 1e-6;
    const midi::Note* fermata = nullptr;
    if (options.fermata_at_bar >= 1.0 && options.fermata_hold > 1.0)
        for (const auto& n : notes)
            if (n.on - first >= fermata_at && (fermata == nullptr || n.on < fermata->on))
                fermata = &n;
    std::vector<double> times;
    times.reserve(2 * notes.size());
    for (const auto& n : notes) {
        times.push_back(n.on - first);
        times.push_back(n.off - first);
    }
    const PerformedTimes performed(std::move(times), options);
    const double extra = fermata == nullptr
                             ? 0.0
                             : (options.fermata_hold - 1.0) * (performed.at(fermata->off - first) -
                                                               performed.at(fermata->on - first));
    std::mt19937 rng(options.seed);
    std::normal_distribution<double> jitter(0.0, options.jitter);
    std::vector<midi::Note> out;
    out.reserve(notes.size());
    for (const auto& n : notes) {
        midi::Note h = n;
        const bool later = fermata != nullptr && n.on > fermata->on;
        const double delay = later ? extra : 0.0;
        const double on = first + performed.at(n.on - first) + delay;
        const double off =
            first + performed.at(n.off - first) + delay +
            (&n == fermata || (!later && fermata != nullptr && n.off > fermata->on) ? extra : 0.0);
        const double shift = options.jitter > 0.0 && n.on > first ? jitter(rng) : 0.0;
        h.on = std::max(first, on + shift);
        h.off = std::max(h.on + 0.001, off + shift);
        out.push_back(h);
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const midi::Note& a, const midi::Note& b) { return a.on < b.on; });
    return out;
}

} // namespace duet::accompany
