#pragma once

#include "midi/note.hpp"

#include <cstdint>
#include <vector>

namespace duet::accompany {

/// How a simulated human departs from the written melody (offline rendering and tests).
struct HumanizeOptions {
    double drift = 0.0;              ///< tempo swings by ±drift (0.2: ±20 %) ...
    double drift_period_bars = 8.0;  ///< ... over a sine of this many bars
    double accelerate_at_bar = 0.0;  ///< from this bar on (1-based, 6.5: mid-bar 6; 0: never) ...
    double accelerate_by = 0.0;      ///< ... the tempo is this much faster (0.2: 20 % faster,
                                     ///< -0.3: 30 % slower), suddenly
    double rubato = 0.0;             ///< gentle local swings: ±rubato (0.1: ±10 %) ...
    double rubato_period_bars = 2.0; ///< ... over a sine of this many bars (a phrase)
    double fermata_at_bar =
        0.0;                   ///< the note starting at this score position (1-based bars, 6.75:
                               ///< beat 4 of bar 6 in 4/4; the first note from there; 0: none) ...
    double fermata_hold = 2.0; ///< ... is held this many times its written length, and every
                               ///< later note comes that much later (the tempo resumes)
    double jitter = 0.0;       ///< sd of each onset's timing error, s (Gaussian)
    std::uint32_t seed = 1;
    double bpm = 90.0; ///< the written tempo of `notes`
    int beats_per_bar = 4;
};

/// The notes as a human might play them: score time s (seconds at the written tempo from the
/// first onset) runs at the rate r(s) = (1 + drift·sin(2π s / P)) · (1 + rubato·sin(2π s / R))
/// · (1 + accelerate_by from the bar accelerate_at_bar on), P = drift_period_bars bars, R =
/// rubato_period_bars bars, so performance time is ∫ ds / r(s). A fermata then holds its note
/// (fermata_hold - 1) times its performed length longer and delays every later note by as much.
/// Each note then moves by its own jitter, keeping its length (at least 1 ms). The first onset
/// stays where it is. Throws std::invalid_argument for a drift outside [0, 0.9), a rubato outside
/// [0, 0.5), an acceleration at or below -0.9, negative jitter, a hold below 1, or a tempo that is
/// not positive.
std::vector<midi::Note> humanize(const std::vector<midi::Note>& notes,
                                 const HumanizeOptions& options);

/// The performance time of score time `s` (seconds from the first onset) under `options`,
/// without jitter or fermata: ∫0^s du / r(u).
double performed_time(double s, const HumanizeOptions& options);

} // namespace duet::accompany
