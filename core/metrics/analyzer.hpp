#pragma once

#include "metrics/bar_grid.hpp"
#include "metrics/entropy.hpp"
#include "metrics/matching.hpp"
#include "metrics/metric.hpp"
#include "metrics/phase.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace duet::metrics {

/// The two players being compared.
enum class Voice : std::uint8_t {
    human,   ///< plays the melody; their first keystroke anchors a tempo grid
    partner, ///< the robot, the synth, or a second pianist playing the chords
};

/// Settings of an Analyzer. Times in seconds.
struct AnalyzerConfig {
    BarGrid grid = BarGrid::from_tempo(90.0, 4);
    /// A voice's heavy beat in bar b is its first keystroke within ±tolerance of the bar line
    /// L_b. Must be >= 0 and below half the shortest bar (so bar windows never overlap).
    double heavy_beat_tolerance = 0.25;
    /// Onsets of one voice within chord_spread after the first onset of a keystroke belong to that
    /// keystroke (a chord, or a hand's spread); the keystroke's time is its first onset. >= 0.
    double chord_spread = 0.03;
    /// Keystroke matching window (see KeystrokeMatcher). >= 0.
    double match_window = 0.25;
    /// Bin width for the entropy of the matched deviations (see shannon_entropy()). > 0.
    double entropy_bin_width = 0.01;
    /// The synchronisation index samples both phases at L_1 − tolerance + n·step, n = 0, 1, ...
    /// >= 1e-6. (L_1: the line of bar 1.) The samples of a stretch where both phases are linear
    /// are summed in closed form, so a fine step costs nothing.
    double phase_sample_step = 0.01;
    /// Bars 1..bar_capacity are measured; later bars are counted (Summary::bars_past_capacity)
    /// and report Reason::past_capacity, nothing else changes. 1..10,000,000.
    std::size_t bar_capacity = 4096;
    /// Keystrokes kept per voice; later keystrokes are counted
    /// (Summary::keystrokes_past_capacity) and otherwise ignored. 1..100,000,000.
    std::size_t keystroke_capacity = 32768;
};

/// What one bar measured. All Metrics carry the reason when absent.
///
/// Phases: each voice's phase is 2π per bar, pinned to its heavy beats — φ(t_b) = 2π(b − 1) at
/// its heavy beat of bar b — and linear in time between the heavy beats of two consecutive bars.
/// Where the voice misses a bar its phase is undefined from its last heavy beat to its next one
/// (not interpolated across the gap), and those instants are not sampled.
struct BarResult {
    std::size_t number = 0; ///< 1-based
    double line = 0.0;      ///< bar line L_b, s
    /// The bar's window has closed (the analysis has passed L_b + tolerance): its heavy beats,
    /// time gap and progression gaps are final. The phase values need the next bar's heavy
    /// beats and are final once the next bar is complete (running_phase_locking keeps growing).
    bool complete = false;
    Metric human_beat;   ///< time of the human's heavy beat, s
    Metric partner_beat; ///< time of the partner's heavy beat, s
    /// TG = t_human − t_partner, s. Positive: the partner struck first (the human is late
    /// relative to the partner); negative: the human struck first.
    Metric time_gap;
    Metric human_progression;      ///< human heavy beat of this bar − that of the previous bar, s
    Metric partner_progression;    ///< the same for the partner, s
    Metric progression_difference; ///< human_progression − partner_progression, s
    /// φH − φR at the human's heavy beat, wrapped into (−π, π]. Negative when the human lags
    /// (≈ −2π·TG / bar duration).
    Metric phase_difference;
    /// SI over the samples whose human phase lies in this bar (human heavy beat of this bar to
    /// that of the next).
    Metric phase_locking;
    /// SI over every sample so far up to and including this bar's.
    Metric running_phase_locking;
};

/// Take-level results so far.
struct Summary {
    std::size_t bars = 0; ///< bars the take has reached (a keystroke at or after L_b − tolerance)
    std::size_t bars_complete = 0;         ///< of those, bars whose windows have closed
    std::size_t bars_measured = 0;         ///< complete bars with heavy beats of both voices
    std::size_t human_beats_missing = 0;   ///< complete bars without a human heavy beat
    std::size_t partner_beats_missing = 0; ///< complete bars without a partner heavy beat
    Metric mean_time_gap;                  ///< mean TG over measured bars, s
    Metric time_gap_sd;       ///< sample standard deviation of TG (needs 2 measured bars), s
    Metric mean_abs_time_gap; ///< mean |TG|, s
    Metric phase_locking;     ///< SI over all phase samples (Eq. 29)
    std::size_t phase_samples = 0;
    Metric mae;     ///< Eq. 27 over the matched keystroke deviations, s
    Metric sae;     ///< Eq. 28, s
    Metric entropy; ///< Eq. 26 of the deviations, bits, at AnalyzerConfig::entropy_bin_width
    std::size_t matches = 0;
    std::size_t partner_unmatched = 0; ///< decided partner keystrokes with no human match
    std::size_t human_unmatched = 0;   ///< human keystrokes not (or not yet) matched
    std::size_t human_keystrokes = 0;
    std::size_t partner_keystrokes = 0;
    /// Onsets not finite, beyond ±kMaxTime, earlier than an onset or advance() already seen, or
    /// fed after finish().
    std::size_t onsets_rejected = 0;
    std::size_t keystrokes_past_capacity = 0;
    std::size_t bars_past_capacity = 0;
};

/// The one metrics engine, for live and offline use. Feed each voice's onsets as they happen
/// (add_onset), tell it the time (advance), and query per-bar results and the summary at any
/// moment; feed a whole recorded take and call finish() for the offline analysis.
///
/// Onsets of both voices must come in time order (one clock, non-decreasing across voices; a
/// live caller merges the two inputs of a cycle by time). An onset earlier than the latest onset
/// or advance() time, non-finite, or beyond ±kMaxTime is rejected and counted
/// (Summary::onsets_rejected).
///
/// Real time: all storage is allocated by the constructor. add_onset, advance, finish, reset and
/// every query are noexcept and do not allocate, lock or do I/O. bar() is O(1), summary() is
/// O(entropy bins); add_onset and advance do work in proportion to what the new time settles
/// (bars closed, partner keystrokes matched, one closed-form phase sum per stretch between heavy
/// beats). Not thread-safe: one thread feeds and queries (a meter plugin's run()).
class Analyzer {
public:
    /// Throws std::invalid_argument naming the offending AnalyzerConfig field.
    explicit Analyzer(AnalyzerConfig config);

    /// One note-on of `voice` at `time` s; implies advance(time).
    void add_onset(Voice voice, double time) noexcept;
    /// No onset earlier than `now` will come: closes bar windows, decides matches, samples phases.
    void advance(double now) noexcept;
    /// The take has ended: advance(+infinity). Further onsets are rejected until reset().
    void finish() noexcept;
    /// Forget the take, keep the configuration and storage.
    void reset() noexcept;

    /// Results of bar `number` (1-based). Bars not yet reached report Reason::not_yet_known, bars
    /// past the capacity Reason::past_capacity, bars past an explicit grid Reason::beyond_grid.
    BarResult bar(std::size_t number) const noexcept;
    Summary summary() const noexcept;

    /// Decided matches so far, in partner order.
    std::span<const KeystrokeMatch> matches() const noexcept { return matcher_.matches(); }
    /// Keystroke times of a voice so far (first onset of each chord), ascending.
    std::span<const double> keystrokes(Voice voice) const noexcept;
    /// The line of bar 1: the human's first keystroke for a tempo grid (Reason::not_yet_known
    /// before it), the first line of an explicit grid.
    Metric first_line() const noexcept;
    const AnalyzerConfig& config() const noexcept { return config_; }

private:
    struct BarState {
        double line = 0.0; ///< a following grid's line, once placed
        double beat[2] = {0.0, 0.0};
        bool found[2] = {false, false};
        PhaseLockingSum samples; ///< samples whose human phase lies in this bar
        PhaseLockingSum running; ///< every sample up to this bar's
    };
    struct VoiceState {
        std::vector<double> keystrokes; ///< capacity reserved at construction
        double last_keystroke = 0.0;    ///< time of the last keystroke, kept or not
        bool any_keystroke = false;
        std::size_t last_found = 0; ///< highest bar with a heavy beat (0: none)
        std::size_t phase_bar = 0;  ///< sampling: last found bar whose beat <= the frontier
        std::size_t phase_scan = 1; ///< sampling: next bar to examine
    };
    /// Where a voice's phase is defined, seen from one instant.
    struct Stretch {
        bool defined = false;
        double until = 0.0; ///< end of the defined stretch, or start of the next one
    };

    static AnalyzerConfig validated(AnalyzerConfig config);
    double line_of(std::size_t number) const noexcept;
    double followed_bar() const noexcept;
    void place_line(double line) noexcept;
    void place_lines_until(double time) noexcept;
    std::size_t bar_at(double time) const noexcept; ///< bar whose window holds time, 0: none
    bool partner_found(std::size_t number) const noexcept;
    void note_keystroke(int voice, double time) noexcept;
    void mark_heavy_beat(int voice, double time) noexcept;
    void note_reached(double time) noexcept;
    void close_bars() noexcept;
    void sample_phases() noexcept;
    Stretch stretch_at(int voice, double time) noexcept;
    void add_samples(double from, double to) noexcept;
    Metric phase_difference_at_human_beat(std::size_t number) const noexcept;
    Metric absent(Reason specific) const noexcept;

    AnalyzerConfig config_;
    std::vector<BarState> bars_; ///< bars_[b − 1] for bar b, sized to the capacity
    VoiceState voices_[2];
    KeystrokeMatcher matcher_;
    DeviationHistogram histogram_;
    std::size_t histogrammed_ = 0; ///< matches already added to the histogram
    PhaseLockingSum all_samples_;
    std::size_t last_sampled_bar_ = 0; ///< highest bar whose running sum is written
    double frontier_ = 0.0;            ///< phase samples before this instant are taken
    bool sampling_ = false;            ///< frontier_ set (bar 1 is known)
    double now_;
    bool anchored_ = false;
    double anchor_ = 0.0;
    std::size_t lines_placed_ = 0; ///< a following grid: bars 1..lines_placed_ have their lines
    double progressions_[kFollowedProgressions] = {}; ///< the human's last bar progressions, s
    std::size_t progressions_seen_ = 0;
    double last_anchor_ = 0.0;        ///< the human keystroke the last placed line followed
    std::size_t last_anchor_bar_ = 0; ///< its bar (0: none yet)
    bool finished_ = false;
    std::size_t reached_ = 0;          ///< bars reached, capped at the capacity
    std::size_t reached_uncapped_ = 0; ///< bars reached, ignoring the capacity
    std::size_t closed_ = 0;           ///< bars 1..closed_ are complete
    std::size_t measured_ = 0;
    std::size_t missing_[2] = {0, 0};
    double gap_mean_ = 0.0, gap_m2_ = 0.0, gap_abs_sum_ = 0.0; ///< Welford's running moments
    std::size_t rejected_ = 0;
    std::size_t past_capacity_[2] = {0, 0};
};

} // namespace duet::metrics
