#include "metrics/bar_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace duet::metrics {

BarGrid BarGrid::from_tempo(double bpm, int beats_per_bar) {
    return steady(Kind::tempo, bpm, beats_per_bar);
}

BarGrid BarGrid::following(double bpm, int beats_per_bar) {
    return steady(Kind::following, bpm, beats_per_bar);
}

BarGrid BarGrid::steady(Kind kind, double bpm, int beats_per_bar) {
    if (!(bpm >= 1.0 && bpm <= 1000.0))
        throw std::invalid_argument("bar grid: tempo " + std::to_string(bpm) +
                                    " BPM is outside 1..1000");
    if (beats_per_bar < 1 || beats_per_bar > 64)
        throw std::invalid_argument("bar grid: " + std::to_string(beats_per_bar) +
                                    " beats per bar is outside 1..64");
    BarGrid grid;
    grid.kind_ = kind;
    grid.bpm_ = bpm;
    grid.beats_ = beats_per_bar;
    return grid;
}

BarGrid BarGrid::from_lines(std::vector<double> lines) {
    if (lines.empty())
        throw std::invalid_argument("bar grid: the list of bar lines is empty");
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (!(std::abs(lines[i]) <= kMaxTime))
            throw std::invalid_argument("bar grid: bar line " + std::to_string(i) +
                                        " is not a time within +-1e9 s");
        if (i > 0 && !(lines[i] > lines[i - 1]))
            throw std::invalid_argument("bar grid: bar line " + std::to_string(i) +
                                        " is not later than the one before");
    }
    BarGrid grid;
    grid.lines_ = std::move(lines);
    return grid;
}

double BarGrid::bar_duration() const noexcept {
    return anchored_by_human() ? 60.0 / bpm_ * beats_ : 0.0;
}

double BarGrid::shortest_bar() const noexcept {
    if (is_tempo())
        return bar_duration();
    if (follows_human())
        return kShortestFollowedBar * bar_duration();
    double shortest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < lines_.size(); ++i)
        shortest = std::min(shortest, lines_[i] - lines_[i - 1]);
    return shortest;
}

std::size_t BarGrid::bar_limit() const noexcept {
    return anchored_by_human() ? std::numeric_limits<std::size_t>::max() : lines_.size();
}

double BarGrid::line(std::size_t number, double anchor) const noexcept {
    if (anchored_by_human())
        return anchor + static_cast<double>(number - 1) * bar_duration();
    return lines_[number - 1];
}

} // namespace duet::metrics
