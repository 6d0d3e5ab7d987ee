#include "settings.hpp"

#include <algorithm>
#include <cmath>

namespace duet::plugins::meter {

namespace {
double finite_or(float value, double fallback) noexcept {
    return std::isfinite(value) ? static_cast<double>(value) : fallback;
}
} // namespace

GridSettings grid_settings(float tempo_bpm, float beats_per_bar, float tolerance,
                           float grid) noexcept {
    const GridSettings defaults;
    GridSettings settings;
    settings.tempo_bpm =
        std::clamp(finite_or(tempo_bpm, defaults.tempo_bpm), min_tempo_bpm, max_tempo_bpm);
    settings.beats_per_bar = static_cast<int>(
        std::lround(std::clamp(finite_or(beats_per_bar, defaults.beats_per_bar),
                               double{min_beats_per_bar}, double{max_beats_per_bar})));
    settings.follow_human = !(grid >= 0.5f); // NaN follows, as the default does
    const double written = 60.0 * settings.beats_per_bar / settings.tempo_bpm;
    const double bar = settings.follow_human ? metrics::kShortestFollowedBar * written : written;
    settings.heavy_beat_tolerance =
        std::clamp(finite_or(tolerance, defaults.heavy_beat_tolerance), 0.0,
                   std::min(max_heavy_beat_tolerance, max_tolerance_fraction_of_bar * bar));
    return settings;
}

metrics::AnalyzerConfig analyzer_config(const GridSettings& settings) {
    metrics::AnalyzerConfig config;
    config.grid = settings.follow_human
                      ? metrics::BarGrid::following(settings.tempo_bpm, settings.beats_per_bar)
                      : metrics::BarGrid::from_tempo(settings.tempo_bpm, settings.beats_per_bar);
    config.heavy_beat_tolerance = settings.heavy_beat_tolerance;
    config.bar_capacity = 4096;
    config.keystroke_capacity = 32768;
    return config;
}

} // namespace duet::plugins::meter
