#pragma once

#include <array>
#include <cstddef>

namespace duet::accompany {

/// Tuning of the beat tracker. Times in seconds; "per beat" means per beat of score time
/// elapsed between two onsets. Costs are in squared standard deviations of onset noise, the unit
/// of a fit's residuals, so they can be weighed against them.
struct TempoTrackerTuning {
    double onset_noise = 0.02;       ///< sd of a human onset around its intended time
    double phase_drift = 0.005;      ///< sd added to the beat's phase per beat elapsed
    double period_drift = 0.06;      ///< sd of the relative change of the beat period per beat
                                     ///< (0.04 lags a ±20 % drift; 0.08 overshoots rubato and
                                     ///< the re-fits of ±30 % changes: docs/accompanist.md)
    double prior_uncertainty = 0.15; ///< sd of the prior tempo, relative to the prior
    double downbeat_window = 0.45;   ///< how close (beats) an onset must be to a bar line, ...
    double strong_beat_window = 0.3; ///< ... to the middle beat of an even meter, ...
    double beat_window = 0.2;        ///< ... to another beat ...
    double half_beat_window = 0.12;  ///< ... or to a half beat to be placed there
    double long_note_beats = 3.0;    ///< past this many beats since the last onset the strong
                                     ///< beats' windows grow in proportion (a tempo misjudged
                                     ///< by 15 % over a whole note still finds its bar line)
    double tempo_range = 2.0;        ///< the tempo stays within prior / range .. prior * range
    double min_bpm = 30.0;           ///< the estimate is kept within these bounds
    double max_bpm = 300.0;
    // Recovery from a sudden change of tempo (the re-fit from the last trusted onset).
    double miss_sd = 3.0;           ///< a placed onset this many sd off its prediction is a miss
    double change_range = 1.6;      ///< periods tried: current / range .. current * range, ...
    int hypotheses = 61;            ///< ... this many, evenly spaced in log period
    double half_beat_cost = 3.0;    ///< cost of placing an onset on a half beat (a sixth of it
                                    ///< when it is an eighth after an onset) ...
    double sixteenth_cost = 3.0;    ///< ... or, in a hypothesis, on a sixteenth, where that
                                    ///< is cheaper than its half beat ...
    double empty_beat_cost = 1.0;   ///< ... per beat it leaves without an onset between two
    double unexplained_cost = 9.0;  ///< cost of an onset skipped (by a hypothesis or the filter)
    double tempo_change_cost = 8.0; ///< cost per squared log ratio of the new period to the old
    double tempo_prior_cost = 30.0; ///< ... and to the musician's (start()'s prior): 2.0 for a
                                    ///< change of 30 %, 14 for twice the tempo (20 let syncopated
                                    ///< bars double it, 40 lost a 30 % slow-down)
    double switch_margin = 3.0;     ///< a hypothesis must beat the filter's own cost by this much
    // An ambiguous placement after a long note (the multi-hypothesis over its position).
    double fork_after = 1.25;    ///< beats since the reference past which an onset may be ...
    double fork_distance = 0.35; ///< ... this close (beats) to another grid position: both are
                                 ///< followed ...
    int fork_onsets = 3;         ///< ... over this many more onsets, and the other wins ...
    double fork_margin = 2.0;    ///< ... when it explains them all this much more cheaply
    // Fermata: a note held much longer than the one before it, across a bar line.
    double hold_ratio = 1.75; ///< gap / previous inter-onset interval that makes a held note
    double hold_pulse = 0.1;  ///< ... after two notes alike within this share (a steady pulse)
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
/// by 20 % the next onset is still taken for the bar line it is, not for the beat beside it; past
/// long_note_beats the windows of those strong beats grow in proportion to the beats elapsed (the
/// error of the tempo adds up over the note). Two beats or more after the last onset, a strong beat
/// whose window holds the onset also wins over a nearer half beat, and the onset is no miss however
/// far off its prediction: that is the metrical prior (after a long note the melody lands on the
/// bar line or the middle of the bar, rarely off the beat), and the error is the drift the long
/// note hid. The onset's timing error then corrects both the phase a and the period T, weighted by
/// their current uncertainties, and the reference moves to the onset's position. Uncertainty grows
/// with the beats elapsed between onsets (phase_drift, period_drift), so after a pause the tracker
/// trusts the next onsets more.
///
/// A filter with a constant-tempo model follows drift and rubato, but not a sudden change of
/// 30 %: after a slow-down from 110 to 80 BPM the next onsets fall between the predicted grid
/// positions (skipped) or on the wrong ones (a quarter note 1.375 beats on looks like a dotted
/// rhythm), and the filter, fed nothing or the wrong positions, never catches up. So the tracker
/// also keeps its last kHistory onsets, and when the newest one misses (skipped, or placed more
/// than miss_sd off its prediction) and so did another of the last four, it tests hypotheses:
/// from the last onset it trusts (placed and not a miss, before the misses: the anchor, whose
/// score position stays), for each of `hypotheses` periods between current / change_range and
/// current · change_range, the onsets since are placed on the nearest half beats, a straight
/// line (phase and period) is fitted to them by least squares, and the hypothesis costs its
/// squared residuals (in onset-noise sds) plus the metrical prior's costs (half_beat_cost per
/// onset on a half beat, a sixth of that for an eighth after an onset, empty_beat_cost per beat
/// left without an onset), unexplained_cost per onset it cannot place, and tempo_change_cost ·
/// ln²(new / old period). A half beat with no onset half a beat before also counts as a miss; a
/// fast note skipped (under 0.3 beat after the one before: sixteenths, ornaments) does not, and a
/// hypothesis may leave no more onsets unexplained than those (or one).
/// When the best hypothesis beats what the filter made of the same onsets (its squared
/// normalized innovations plus the same metrical costs, unexplained_cost for each one it
/// skipped) by switch_margin, the state
/// becomes the fit: phase and period and their covariance from the least squares. Counting beats
/// from the anchor keeps the bar: the chords come back on the human's downbeats, not on a beat
/// beside them. The half-beat cost is what tells a quarter note at 77 BPM from a dotted rhythm at
/// 110 (1.43 beats of 110 is nearly 1.5), the empty-beat cost what tells it from half notes at
/// 154, and the tempo-change cost keeps the tempo where nothing tells. Pop melodies syncopate by
/// sixteenths (a note on the last sixteenth of a beat, tied over), which the filter skips or
/// takes for offbeats, so they look like misses. Three rules keep such a melody, played steadily,
/// from being re-fitted to another tempo (it was: a bar of quarter, quarter, dotted eighth from
/// its last sixteenth, quarter at 96 BPM ended at 192): a hypothesis may place an onset on a
/// sixteenth at sixteenth_cost, where that is cheaper than its half beat; the best hypothesis
/// must also beat the current tempo re-fitted (the filter cannot place a syncopation, a
/// hypothesis can) by switch_margin; and a tempo away from the musician's costs
/// tempo_prior_cost · ln²(new / prior), which keeps the octave errors (twice or half the tempo)
/// of beat tracking out. On 25 POP909 validation songs this took the re-fits from 348 in 72
/// phrases, which lost 4 % of the bars' chords, to about 90 (docs/accompanist.md). The filter's own
/// skipped onsets keep unexplained_cost: made as cheap near a sixteenth, they hid the drift of
/// jingle bells' quarter notes.
///
/// The placement itself can be ambiguous: under a drifting tempo the filter lags, and a dotted
/// quarter after a quarter note came 1.76 predicted beats later, nearer the bar line (a half note)
/// than its half beat; taken for the bar line, the filter sped up while the human slowed, and the
/// bar was lost (jingle bells under a ±20 % drift). So an onset at least fork_after beats after the
/// reference that lies within fork_distance of another grid position is followed both ways (a
/// small multi-hypothesis): a second filter state takes the other placement, both take the next
/// fork_onsets onsets, each placing and updating by its own prediction, and when the other's cost
/// (squared normalized innovations plus the metrical prior, unexplained_cost per onset it cannot
/// place) is fork_margin below the filter's, the filter takes its state and the onsets its
/// positions (revisions()). One fork runs at a time; a fermata or a re-fit ends it. The engine's
/// strokes committed meanwhile stay where they were committed.
///
/// A fermata (a note held much longer than written, then the tempo resumes) cannot be told from
/// a long note by timing alone. One place is clear: after a steady pulse (the two notes before
/// it alike within hold_pulse), a note from a beat held across a bar line, at least hold_ratio
/// times as long as the note before it, with the next onset not on a bar line by the
/// prediction: the next onset is taken for that bar line (the held note's end) and only
/// the phase is reset; the period, which the hold says nothing about, stays. A hold elsewhere in
/// the bar is taken as the long note it looks like, and so is one after an uneven rhythm: there
/// it is the tie of a syncopation far more often than a fermata.
///
/// The tempo is kept within tempo_range around the prior (the musician set it), so a misplaced
/// onset cannot make it run away, and within min_bpm..max_bpm.
///
/// Why this model: a Kalman filter on phase and period is the standard score-free tempo model of
/// interactive accompaniment (the ACCompanion uses it besides adaptation-anticipation models); it
/// corrects phase and tempo together with gains that follow from stated noise levels instead of
/// hand-tuned constants, stays stable when onsets are sparse, and costs a few multiplications per
/// onset. The hypothesis test is the multi-hypothesis step of beat trackers (several tempo and
/// phase hypotheses, scored on the recent onsets), run only when the one hypothesis the filter
/// keeps stops explaining them: a few thousand multiplications, rarely. The paper's per-bar
/// re-synchronisation is the special case that only corrects the phase at downbeats; it cannot
/// follow a drifting tempo within a bar.
///
/// A third state (the tempo's rate of change, a constant-acceleration model) was measured and not
/// kept: against a ±20 % drift it lowered the mean gap at the engine's bar lines, but a rate learnt
/// from a misplaced onset extrapolates the error, so it lost more of the human's true downbeats,
/// and it overshot rubato (docs/accompanist.md).
///
/// Everything is noexcept and allocation-free (fixed arrays); the object is a few hundred bytes.
class TempoTracker {
public:
    /// Onsets remembered for the hypothesis test.
    static constexpr std::size_t kHistory = 8;

    TempoTracker() noexcept = default;
    explicit TempoTracker(const TempoTrackerTuning& tuning) noexcept;

    /// Starts tracking: the onset at `time` is score position `position` (0: beat 1 of bar 1; a
    /// pickup of p beats: -p), the tempo is `prior_bpm` (clamped to the tuning's bounds),
    /// `beats_per_bar` beats to the bar.
    void start(double time, double prior_bpm, int beats_per_bar = 4,
               double position = 0.0) noexcept;

    /// Takes one onset (its time in seconds, not before the previous one by much). Returns the
    /// score position (beats) it was placed on, or NaN when it was skipped (before start(),
    /// ambiguous, not finite, or earlier than the reference position).
    double observe(double time) noexcept;

    /// Renumbers the score: every position moves by `beats` (the bar lines stay at multiples of
    /// the meter, so the bar clock moves by -beats). For a pickup found after the fact.
    void shift(double beats) noexcept;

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
    /// Times a hypothesis replaced the filter's state, and holds taken for fermatas, since start().
    [[nodiscard]] int recoveries() const noexcept { return recoveries_; }
    [[nodiscard]] int holds() const noexcept { return holds_; }
    /// Times the other placement of an ambiguous onset won, since start().
    [[nodiscard]] int revisions() const noexcept { return revisions_; }
    /// The standard deviation of the predicted time of the reference position, s.
    [[nodiscard]] double phase_sd() const noexcept;

private:
    struct Onset {
        double time = 0.0;
        double position = 0.0; ///< NaN: skipped
        double cost = 0.0;     ///< what the filter made of it: z², or unexplained_cost
        bool miss = false;
    };
    struct Fit {
        double cost = 0.0;
        int unexplained = 0; ///< onsets it could not place
        double time = 0.0;   ///< fitted time of `position`
        double position = 0.0;
        double period = 0.0;
        double p_aa = 0.0, p_at = 0.0, p_tt = 0.0;
        std::array<double, kHistory> positions{}; ///< of the window's onsets (NaN: unexplained)
    };

    /// The filter's state: the reference position and its time, the period, their covariance.
    struct Filter {
        double beats = 0.0, time = 0.0, period = 0.0;
        double p_aa = 0.0, p_at = 0.0, p_tt = 0.0;
    };
    /// The other placement of an ambiguous onset, followed beside the filter.
    struct Fork {
        bool active = false;
        Filter filter{};
        double cost = 0.0, filter_cost = 0.0; ///< of the onsets since, each account's
        int onsets = 0;                       ///< onsets since (the ambiguous one included)
        std::array<double, kHistory> positions{};
    };
    /// The grid position the onset at `raw` (beats by the prediction) is placed on, or NaN.
    [[nodiscard]] double place(double raw) const noexcept;
    /// The other position an onset placed on `position` may be on, or NaN when it is clear.
    [[nodiscard]] double alternative(double raw, double position) const noexcept;
    /// The Kalman step for an onset at `time` on `position`; returns its squared normalized
    /// innovation.
    double update(double position, double time) noexcept;
    [[nodiscard]] Filter state() const noexcept;
    void set_state(const Filter& filter) noexcept;
    /// Feeds the onset to the fork's filter; switches to it when it has won (true).
    bool follow_alternative(double time, double filter_cost) noexcept;

    /// How far (beats) an onset may lie from `position` to be placed on it.
    [[nodiscard]] double window(double position) const noexcept;
    [[nodiscard]] bool bar_line(double position) const noexcept;
    /// The bar line a fermata's next onset at `raw` is taken for, or NaN.
    [[nodiscard]] double held_bar_line(double time, double raw, double normal) const noexcept;
    /// The metrical prior's cost of an onset at `position`, `after` beats after the one before.
    [[nodiscard]] double placement_cost(double position, double after) const noexcept;
    void remember(const Onset& onset) noexcept;
    [[nodiscard]] const Onset& recent(std::size_t age) const noexcept; ///< 0: the newest
    [[nodiscard]] Onset& recent(std::size_t age) noexcept;
    /// The hypothesis test after a miss; true when it replaced the state.
    bool recover() noexcept;
    /// Hypothesis `period` for the onsets of ages anchor-1 .. 0 from the onset of age `anchor`.
    [[nodiscard]] bool fit(std::size_t anchor, double period, Fit& out) const noexcept;

    TempoTrackerTuning tuning_{};
    bool started_ = false;
    double reference_beats_ = 0.0; ///< b0
    double reference_time_ = 0.0;  ///< a
    double period_ = 60.0 / 90.0;  ///< T
    double min_period_ = 0.2, max_period_ = 2.0;
    double prior_period_ = 60.0 / 90.0; ///< the musician's tempo, given to start()
    int beats_per_bar_ = 4;
    // Covariance of (a, T).
    double p_aa_ = 0.0, p_at_ = 0.0, p_tt_ = 0.0;
    int used_ = 0, skipped_ = 0, recoveries_ = 0, holds_ = 0, revisions_ = 0;
    Fork fork_{};
    std::array<Onset, kHistory> history_{};
    std::size_t next_ = 0, count_ = 0;
};

} // namespace duet::accompany
