#pragma once

#include "metrics/analyzer.hpp"

namespace duet::plugins::meter {

/// The controls that shape the Analyzer's bar grid. Changing them starts a new take: the
/// Analyzer is rebuilt (off the audio thread, through the LV2 worker).
struct GridSettings {
    double tempo_bpm = 90.0;
    int beats_per_bar = 4;
    double heavy_beat_tolerance = 0.25; ///< s
    bool follow_human = true;           ///< the grid follows the human (else a steady tempo)
    friend bool operator==(const GridSettings&, const GridSettings&) = default;
};

/// Ranges of the controls, as declared in meter.ttl.
inline constexpr double min_tempo_bpm = 20.0;
inline constexpr double max_tempo_bpm = 400.0;
inline constexpr int min_beats_per_bar = 1;
inline constexpr int max_beats_per_bar = 16;
inline constexpr double max_heavy_beat_tolerance = 1.0; ///< s
/// The tolerance must stay below half a bar (bar windows never overlap): it is capped at this
/// fraction of the bar.
inline constexpr double max_tolerance_fraction_of_bar = 0.49;

/// Settings from raw control values: a non-finite value takes the default, others are clamped
/// into the declared ranges (beats rounded to the nearest integer), and the tolerance is capped at
/// max_tolerance_fraction_of_bar of the grid's shortest bar (for a following grid, the shortest
/// bar it follows to). `grid` below 0.5 follows the human. Real-time safe.
GridSettings grid_settings(float tempo_bpm, float beats_per_bar, float tolerance,
                           float grid) noexcept;

/// The Analyzer configuration for `settings`, with the meter's capacities (4096 bars, 32768
/// keystrokes per voice: three hours at 90 BPM). Valid for every result of grid_settings().
metrics::AnalyzerConfig analyzer_config(const GridSettings& settings);

} // namespace duet::plugins::meter
