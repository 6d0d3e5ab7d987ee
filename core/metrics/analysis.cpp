#include "metrics/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace duet::metrics {

namespace {
constexpr std::size_t kMaxOfflineBars = 100'000;

bool in_range(double time) {
    return std::abs(time) <= kMaxTime;
}

/// Capacities that fit the take: every keystroke, and every bar up to the last onset.
AnalyzerConfig fitted(AnalyzerConfig config, std::span<const midi::Note> human,
                      std::span<const midi::Note> partner) {
    config.keystroke_capacity = std::max({config.keystroke_capacity, human.size(), partner.size()});
    std::size_t bars = 1;
    if (config.grid.anchored_by_human()) {
        double anchor = kMaxTime, latest = -kMaxTime;
        for (const auto& n : human)
            if (in_range(n.on))
                anchor = std::min(anchor, n.on);
        for (auto notes : {human, partner})
            for (const auto& n : notes)
                if (in_range(n.on))
                    latest = std::max(latest, n.on);
        if (latest >= anchor) {
            const double span =
                (latest - anchor + config.heavy_beat_tolerance) / config.grid.shortest_bar();
            bars = static_cast<std::size_t>(
                std::min(std::floor(span) + 2.0, static_cast<double>(kMaxOfflineBars)));
        }
    } else {
        bars = std::min(config.grid.lines().size(), kMaxOfflineBars);
    }
    config.bar_capacity = std::max(config.bar_capacity, bars);
    return config;
}
} // namespace

std::vector<std::optional<double>> progression_series(std::span<const BarResult> bars,
                                                      Voice voice) {
    std::vector<std::optional<double>> series;
    series.reserve(bars.size());
    for (const BarResult& bar : bars) {
        const Metric& gap = voice == Voice::human ? bar.human_progression : bar.partner_progression;
        series.push_back(gap ? std::optional<double>(gap.value()) : std::nullopt);
    }
    return series;
}

TakeAnalysis analyze_take(std::span<const midi::Note> human, std::span<const midi::Note> partner,
                          const AnalysisOptions& options) {
    Analyzer analyzer(fitted(options.analyzer, human, partner));

    // Both voices' onsets on one clock, in time order (the human first at equal times); onsets
    // that are not finite go last, where the analyzer rejects and counts them.
    std::vector<std::pair<double, Voice>> onsets;
    onsets.reserve(human.size() + partner.size());
    for (const auto& n : human)
        onsets.emplace_back(n.on, Voice::human);
    for (const auto& n : partner)
        onsets.emplace_back(n.on, Voice::partner);
    const auto finite_end = std::stable_partition(
        onsets.begin(), onsets.end(), [](const auto& o) { return std::isfinite(o.first); });
    std::stable_sort(onsets.begin(), finite_end, [](const auto& a, const auto& b) {
        return a.first < b.first ||
               (a.first == b.first && a.second == Voice::human && b.second == Voice::partner);
    });
    for (const auto& [time, voice] : onsets)
        analyzer.add_onset(voice, time);
    analyzer.finish();

    TakeAnalysis result;
    result.config = analyzer.config();
    result.transfer_entropy_options = options.transfer_entropy;
    result.first_line = analyzer.first_line();
    result.summary = analyzer.summary();
    result.bars.reserve(result.summary.bars);
    for (std::size_t b = 1; b <= result.summary.bars; ++b) {
        result.bars.push_back(analyzer.bar(b));
        if (!result.bars.back().human_beat)
            result.missing_human_bars.push_back(b);
        if (!result.bars.back().partner_beat)
            result.missing_partner_bars.push_back(b);
    }
    const auto matches = analyzer.matches();
    result.matches.assign(matches.begin(), matches.end());
    const auto human_keys = analyzer.keystrokes(Voice::human);
    const auto partner_keys = analyzer.keystrokes(Voice::partner);
    result.human_keystrokes.assign(human_keys.begin(), human_keys.end());
    result.partner_keystrokes.assign(partner_keys.begin(), partner_keys.end());

    const auto human_series = progression_series(result.bars, Voice::human);
    const auto partner_series = progression_series(result.bars, Voice::partner);
    result.partner_to_human =
        transfer_entropy_with_surrogates(partner_series, human_series, options.transfer_entropy);
    result.human_to_partner =
        transfer_entropy_with_surrogates(human_series, partner_series, options.transfer_entropy);
    return result;
}

} // namespace duet::metrics
