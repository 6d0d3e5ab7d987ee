#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace duet::metrics {

/// Times the metrics accept, s: onsets and bar lines beyond ±kMaxTime (about 31 years) are
/// rejected, which keeps every sum and bar index well inside double precision.
inline constexpr double kMaxTime = 1e9;

/// A following grid's bar stays within these fractions of the written bar, whatever the human's
/// downbeats say (a slip of the hand is not a tempo change of half or double).
inline constexpr double kShortestFollowedBar = 2.0 / 3.0;
inline constexpr double kLongestFollowedBar = 3.0 / 2.0;
/// A following grid's bar length is the median of the human's last this many bar progressions.
inline constexpr std::size_t kFollowedProgressions = 3;

/// Where the bar lines lie. Bars are numbered from 1, and the human's first keystroke is beat 1
/// of bar 1 in both grids anchored by the human:
/// - tempo: a steady tempo from that keystroke on (a metronome's grid);
/// - following: the lines follow the human's downbeats, as a musician listening would. When a
///   bar's window closes, the next line is placed one bar after the human's keystroke nearest the
///   line in that window (after the line itself where the human played none there), the bar
///   being the median of the human's last three bar lengths between those keystrokes (the
///   written bar until one is known), kept within kShortestFollowedBar..kLongestFollowedBar of
///   the written bar. The heavy beats are still each window's first keystrokes. The Analyzer
///   places these lines as the take goes;
/// - lines: an explicit list of bar-line times.
class BarGrid {
public:
    enum class Kind { tempo, following, lines };

    /// Bars of `beats_per_bar` beats at `bpm` quarter notes per minute; bar b starts at
    /// anchor + (b − 1) · bar_duration(), the anchor being the human's first keystroke.
    /// Throws std::invalid_argument unless 1 <= bpm <= 1000 and 1 <= beats_per_bar <= 64.
    static BarGrid from_tempo(double bpm, int beats_per_bar = 4);

    /// Bars that follow the human's downbeats, starting from `beats_per_bar` beats at `bpm` (the
    /// written bar). Throws as from_tempo does.
    static BarGrid following(double bpm, int beats_per_bar = 4);

    /// Bar b starts at lines[b − 1] (seconds within ±1e9, strictly increasing, at least one);
    /// there are no bars after the last line's. Throws std::invalid_argument naming the offending
    /// index.
    static BarGrid from_lines(std::vector<double> lines);

    Kind kind() const noexcept { return kind_; }
    /// True for a steady tempo grid.
    bool is_tempo() const noexcept { return kind_ == Kind::tempo; }
    /// True for a grid that follows the human's downbeats.
    bool follows_human() const noexcept { return kind_ == Kind::following; }
    /// True for the grids whose bar 1 is the human's first keystroke (tempo and following).
    bool anchored_by_human() const noexcept { return kind_ != Kind::lines; }
    double bpm() const noexcept { return bpm_; }          ///< tempo and following grids (else 0)
    int beats_per_bar() const noexcept { return beats_; } ///< tempo and following grids (else 0)
    /// The written bar of a tempo or following grid (else 0), s.
    double bar_duration() const noexcept;
    std::span<const double> lines() const noexcept { return lines_; } ///< explicit grid only

    /// The shortest bar: bar_duration() for a tempo grid, kShortestFollowedBar of it for a
    /// following grid, the least gap between successive lines for an explicit one (+infinity with
    /// a single line).
    double shortest_bar() const noexcept;

    /// Number of bars the grid can hold: unbounded (SIZE_MAX) for the grids anchored by the
    /// human, lines().size() for an explicit one.
    std::size_t bar_limit() const noexcept;

    /// Time of the line of bar `number` (1-based, <= bar_limit()), given the anchor (the human's
    /// first keystroke; ignored by an explicit grid). For a following grid this is where the
    /// written bars would put it; the Analyzer moves the lines with the human.
    double line(std::size_t number, double anchor) const noexcept;

private:
    BarGrid() = default;
    static BarGrid steady(Kind kind, double bpm, int beats_per_bar);
    Kind kind_ = Kind::lines;
    double bpm_ = 0.0;
    int beats_ = 0;
    std::vector<double> lines_;
};

} // namespace duet::metrics
