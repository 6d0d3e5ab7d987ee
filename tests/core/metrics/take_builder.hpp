#pragma once

#include "metrics/analysis.hpp"
#include "metrics/analyzer.hpp"
#include "midi/note.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace duet::metrics::test {

/// A uniform number in [0, 1) from the generator's top 53 bits (the same on every platform).
inline double unit(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1p-53;
}

/// Notes at the given onsets (100 ms long, middle C).
inline std::vector<midi::Note> notes_at(const std::vector<double>& onsets, int pitch = 60) {
    std::vector<midi::Note> notes;
    for (double on : onsets)
        notes.push_back({static_cast<std::uint8_t>(pitch), 100, on, on + 0.1, 0});
    return notes;
}

/// A config at `bpm` in 4/4 with the other settings at their defaults.
inline AnalyzerConfig config_at(double bpm) {
    AnalyzerConfig config;
    config.grid = BarGrid::from_tempo(bpm, 4);
    return config;
}

/// Every Metric of a bar either has a finite value or a reason.
inline void expect_no_nan(const BarResult& bar) {
    for (const Metric* m :
         {&bar.human_beat, &bar.partner_beat, &bar.time_gap, &bar.human_progression,
          &bar.partner_progression, &bar.progression_difference, &bar.phase_difference,
          &bar.phase_locking, &bar.running_phase_locking}) {
        if (m->has_value()) {
            EXPECT_TRUE(std::isfinite(m->value())) << "bar " << bar.number;
        } else {
            EXPECT_NE(m->reason(), Reason::none) << "bar " << bar.number;
        }
    }
}

inline void expect_no_nan(const Summary& s) {
    for (const Metric* m : {&s.mean_time_gap, &s.time_gap_sd, &s.mean_abs_time_gap,
                            &s.phase_locking, &s.mae, &s.sae, &s.entropy}) {
        if (m->has_value()) {
            EXPECT_TRUE(std::isfinite(m->value()));
        }
    }
}

} // namespace duet::metrics::test
