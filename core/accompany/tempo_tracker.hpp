#pragma once

namespace duet::accompany {

/// Tuning of the beat tracker. Times in seconds; "per beat" means per beat of score time
/// elapsed between two onsets.
struct TempoTrackerTuning {
    double onset_noise = 0.02;       ///< sd of a human onset around its intended time
    double phase_drift = 0.005;      ///< sd added to the beat's phase per beat elapsed
    double period_drift = 0.08;      ///< sd of the relative change of the beat period per beat
    double prior_uncertainty = 0.15; ///< sd of the prior tempo, relative to the prior
    double downbeat_window = 0.45;   ///< how close (beats) an onset must be to a bar line, ...
    double strong_beat_window = 0.3; ///< ... to the middle beat of an even meter, ...
    double beat_window = 0.2;        ///< ... to another beat ...
    double half_beat_window = 0.12;  ///< ... or to a half beat to be placed there
    double tempo_range = 1.5;        ///< the tempo stays within prior / range .. prior * range
    double min_bpm = 30.0;           ///< the estimate is kept within these bounds
    double max_bpm = 300.0;
};

/// Follows the human's beat from note onsets alone (no score), with a two-state Kalman filter on
/// (time of a reference beat position, beat period) under a constant-tempo model:
///
///   predicted time of score position b = a + (b - b0) · T
///
/// Each onset is placed on a score position of that prediction: of the bar lines, beats and half
/// beats nearby, the one it is closest to relative to that position's window, if it lies inside
/// it; else nowhere (an onset between the grid positions carries no reliable phase information and
/// is skipped). Two beats or more after the last placed onset, the windows widen with metrical
/// weight (beat, the middle of an even bar, the bar line) because timing errors add up over long
/// notes and melodies land on strong beats after them: after a whole note whose tempo was misjudged
/// by 20 % the next onset is still taken for the bar line it is, not for the beat beside it. The
/// tempo is kept within a range around the prior (the musician set it), so a misplaced onset cannot
/// make it run away. The onset's timing error then corrects both the phase a and the period T,
/// weighted by their current uncertainties, and the reference moves to the onset's position.
/// Uncertainty grows with the beats elapsed between onsets (phase_drift, period_drift), so after a
/// pause the tracker trusts the next onsets more, and a sudden change of tempo is followed within a
/// few onsets.
///
/// Why this model: a Kalman filter on phase and period is the standard score-free tempo model of
/// interactive accompaniment (the ACCompanion uses it besides adaptation-anticipation models); it
/// corrects phase and tempo together with gains that follow from stated noise levels instead of
/// hand-tuned constants, stays stable when onsets are sparse, and costs a few multiplications per
/// onset with no allocation. The paper's per-bar re-synchronisation is the special case that only
/// corrects the phase at downbeats; it cannot follow a drifting tempo within a bar.
///
/// Everything is noexcept and allocation-free; the object is a few doubles.
class TempoTracker {
public:
    TempoTracker() noexcept = default;
    explicit TempoTracker(const TempoTrackerTuning& tuning) noexcept;

    /// Starts tracking: the onset at `time` is score position 0 (beat 1 of bar 1), the tempo is
    /// `prior_bpm` (clamped to the tuning's bounds), `beats_per_bar` beats to the bar.
    void start(double time, double prior_bpm, int beats_per_bar = 4) noexcept;

    /// Takes one onset (its time in seconds, not before the previous one by much). Returns the
    /// score position (beats) it was placed on, or a negative value when it was skipped (before
    /// start(), ambiguous, not finite, or earlier than the reference position).
    double observe(double time) noexcept;

    /// The predicted time of score position `beats`.
    [[nodiscard]] double time_of(double beats) const noexcept;
    /// The score position (beats, fractional) at `time` by the current estimate.
    [[nodiscard]] double position_at(double time) const noexcept;

    [[nodiscard]] double period() const noexcept { return period_; }
    [[nodiscard]] double bpm() const noexcept { return 60.0 / period_; }
    [[nodiscard]] bool started() const noexcept { return started_; }
    /// Onsets used and skipped since start().
    [[nodiscard]] int onsets_used() const noexcept { return used_; }
    [[nodiscard]] int onsets_skipped() const noexcept { return skipped_; }
    /// The standard deviation of the predicted time of the reference position, s.
    [[nodiscard]] double phase_sd() const noexcept;

private:
    /// How far (beats) an onset may lie from `position` to be placed on it.
    [[nodiscard]] double window(double position) const noexcept;

    TempoTrackerTuning tuning_{};
    bool started_ = false;
    double reference_beats_ = 0.0; ///< b0
    double reference_time_ = 0.0;  ///< a
    double period_ = 60.0 / 90.0;  ///< T
    double min_period_ = 0.2, max_period_ = 2.0;
    int beats_per_bar_ = 4;
    // Covariance of (a, T).
    double p_aa_ = 0.0, p_at_ = 0.0, p_tt_ = 0.0;
    int used_ = 0, skipped_ = 0;
};

} // namespace duet::accompany
