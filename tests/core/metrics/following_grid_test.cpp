// The bar grid that follows the human's downbeats, on takes worked by hand: 120 BPM in 4/4 is a
// written bar of 2 s, the heavy-beat tolerance is the default 0.25 s.
#include "metrics/analyzer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet::metrics::following_grid_test {

AnalyzerConfig following_at_120() {
    AnalyzerConfig config;
    config.grid = BarGrid::following(120.0, 4);
    return config;
}

AnalyzerConfig steady_at_120() {
    AnalyzerConfig config;
    config.grid = BarGrid::from_tempo(120.0, 4);
    return config;
}

/// The human plays quarter notes, four to each bar starting at `downbeats` (bar b lasting until
/// the next downbeat), and skips the downbeat of the bars in `rests` (it plays the other three);
/// the partner strikes `partner_offset` after each downbeat of the human's bars. Fed in time
/// order, then finished.
void play(Analyzer& analyzer, const std::vector<double>& downbeats, double partner_offset,
          const std::vector<std::size_t>& rests = {}) {
    struct Onset {
        double time;
        Voice voice;
    };
    std::vector<Onset> onsets;
    for (std::size_t b = 0; b + 1 < downbeats.size(); ++b) {
        const double quarter = (downbeats[b + 1] - downbeats[b]) / 4.0;
        const bool rest = std::find(rests.begin(), rests.end(), b + 1) != rests.end();
        for (int beat = rest ? 1 : 0; beat < 4; ++beat)
            onsets.push_back({downbeats[b] + beat * quarter, Voice::human});
        onsets.push_back({downbeats[b] + partner_offset, Voice::partner});
    }
    std::stable_sort(onsets.begin(), onsets.end(),
                     [](const Onset& a, const Onset& b) { return a.time < b.time; });
    for (const Onset& onset : onsets)
        analyzer.add_onset(onset.voice, onset.time);
    analyzer.finish();
}

// The human slows by a tenth of a second a bar: bars of 2.0, 2.1, ..., 2.6 s.
const std::vector<double> kSlowing = {0.0, 2.0, 4.1, 6.3, 8.6, 11.0, 13.5, 16.1, 18.8};

TEST(FollowingGrid, AHumanWhoSlowsKeepsEveryBarWhereASteadyGridLosesThem) {
    Analyzer following(following_at_120());
    play(following, kSlowing, 0.030);
    // L1 = 0, the first keystroke. Each next line is the human's downbeat plus the median of
    // their last (up to three) bar progressions, the written 2 s before any:
    //   L2 = 0 + 2 = 2.0;  L3 = 2.0 + 2.0 = 4.0;  L4 = 4.1 + median{2.0, 2.1} = 6.15;
    //   L5 = 6.3 + median{2.0, 2.1, 2.2} = 8.4;  L6 = 8.6 + 2.2 = 10.8;  L7 = 11.0 + 2.3 = 13.3;
    //   L8 = 13.5 + 2.4 = 15.9. Each downbeat lies within 0.2 s of its line: every bar is found.
    const std::vector<double> lines = {0.0, 2.0, 4.0, 6.15, 8.4, 10.8, 13.3, 15.9};
    const Summary s = following.summary();
    EXPECT_EQ(s.bars_measured, 8u);
    EXPECT_EQ(s.human_beats_missing, 0u);
    EXPECT_EQ(s.partner_beats_missing, 0u);
    for (std::size_t b = 1; b <= lines.size(); ++b) {
        SCOPED_TRACE("bar " + std::to_string(b));
        const BarResult bar = following.bar(b);
        EXPECT_NEAR(bar.line, lines[b - 1], 1e-9);
        EXPECT_NEAR(bar.human_beat.value_or(-1.0), kSlowing[b - 1], 1e-9);
        EXPECT_NEAR(bar.time_gap.value_or(-1.0), -0.030, 1e-9);
    }
    EXPECT_NEAR(s.mean_abs_time_gap.value_or(-1.0), 0.030, 1e-9);

    // The metronome's grid: bar 4's line is 6.0, and the human's downbeat 6.3 and the partner's
    // 6.33 are more than 0.25 s off; from then on both are further off every bar. Its windows
    // catch the human's other quarter notes (8.025 in bar 5's, 9.8 in bar 6's) but not the
    // partner's chords: only bars 1-3 and 8 (16.1 and 16.13 against 16.0) are measured.
    Analyzer steady(steady_at_120());
    play(steady, kSlowing, 0.030);
    EXPECT_EQ(steady.summary().bars_measured, 4u);
    EXPECT_EQ(steady.bar(4).partner_beat.reason(), Reason::partner_beat_missing);
    EXPECT_NEAR(steady.bar(5).human_beat.value_or(-1.0), 8.025, 1e-9);
}

TEST(FollowingGrid, ABarWhoseDownbeatTheHumanRestsKeepsTheBarLength) {
    // Steady 2 s bars; in bar 3 the human rests on the downbeat (plays 4.5, 5.0, 5.5). Bar 3's
    // window [3.75, 4.25] holds no human keystroke: its beat is missing, and bar 4's line is a
    // bar after bar 3's own, 4.0 + 2.0 = 6.0. Bar 4's human progression spans two bars:
    // (6.0 − 2.0) / 2 = 2.0 s a bar, so the lines stay on the downbeats.
    Analyzer analyzer(following_at_120());
    play(analyzer, {0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0}, -0.020, {3});
    const Summary s = analyzer.summary();
    EXPECT_EQ(s.human_beats_missing, 1u);
    EXPECT_EQ(analyzer.bar(3).human_beat.reason(), Reason::human_beat_missing);
    EXPECT_NEAR(analyzer.bar(3).partner_beat.value_or(-1.0), 3.98, 1e-9);
    for (std::size_t b = 1; b <= 6; ++b)
        EXPECT_NEAR(analyzer.bar(b).line, 2.0 * static_cast<double>(b - 1), 1e-9) << b;
    EXPECT_EQ(s.bars_measured, 5u);
    EXPECT_NEAR(s.mean_time_gap.value_or(-1.0), 0.020, 1e-9);
}

TEST(FollowingGrid, AGraceNoteBeforeTheDownbeatDoesNotDragTheLines) {
    // Steady quarter notes (2 s bars), and in bar 3 a grace note 0.2 s before the downbeat:
    // 3.8, then 4.0. The grace note is bar 3's heavy beat (the first keystroke in its window),
    // but the next line follows the keystroke nearest bar 3's line, the downbeat 4.0:
    // L4 = 4.0 + median{2.0, 2.0} = 6.0. (Following the grace note would put it at 5.8.)
    Analyzer analyzer(following_at_120());
    std::vector<double> human = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 3.8};
    for (double t = 4.0; t < 14.0; t += 0.5)
        human.push_back(t);
    for (double t : human)
        analyzer.add_onset(Voice::human, t);
    analyzer.finish();
    EXPECT_NEAR(analyzer.bar(3).human_beat.value_or(-1.0), 3.8, 1e-9);
    for (std::size_t b = 1; b <= 7; ++b)
        EXPECT_NEAR(analyzer.bar(b).line, 2.0 * static_cast<double>(b - 1), 1e-9) << b;
    EXPECT_NEAR(analyzer.bar(4).human_beat.value_or(-1.0), 6.0, 1e-9);
    EXPECT_EQ(analyzer.summary().human_beats_missing, 0u);
}

TEST(FollowingGrid, TheToleranceMustLeaveRoomForTheShortestFollowedBar) {
    // A followed bar may shrink to 2/3 of the written 2 s, 1.333 s: the tolerance must stay
    // below half of that, 0.667 s. A steady grid allows up to half of 2 s.
    AnalyzerConfig following = following_at_120();
    following.heavy_beat_tolerance = 0.7;
    EXPECT_THROW(Analyzer{following}, std::invalid_argument);
    following.heavy_beat_tolerance = 0.6;
    EXPECT_NO_THROW(Analyzer{following});
    AnalyzerConfig steady = steady_at_120();
    steady.heavy_beat_tolerance = 0.7;
    EXPECT_NO_THROW(Analyzer{steady});
    EXPECT_TRUE(BarGrid::following(120.0).follows_human());
    EXPECT_TRUE(BarGrid::following(120.0).anchored_by_human());
    EXPECT_FALSE(BarGrid::following(120.0).is_tempo());
    EXPECT_DOUBLE_EQ(BarGrid::following(120.0).shortest_bar(), 4.0 / 3.0);
    EXPECT_THROW(BarGrid::following(0.5), std::invalid_argument);
}

TEST(FollowingGrid, ResetForgetsTheFollowedLines) {
    Analyzer analyzer(following_at_120());
    play(analyzer, kSlowing, 0.030);
    analyzer.reset();
    play(analyzer, {10.0, 12.0, 14.0, 16.0}, 0.010);
    EXPECT_NEAR(analyzer.bar(2).line, 12.0, 1e-9);
    EXPECT_NEAR(analyzer.bar(3).line, 14.0, 1e-9);
    EXPECT_EQ(analyzer.summary().bars_measured, 3u);
}

} // namespace duet::metrics::following_grid_test
