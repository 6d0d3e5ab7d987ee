// The engine follows a human who drifts and jitters: the chord strokes on the bar lines must land
// on the human's downbeats. Known answer: the human's downbeat onsets, computed from the same
// drift model the melody was bent with.
#include "accompany/engine.hpp"
#include "accompany/humanize.hpp"
#include "performance.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

using test::kRate;

/// 16 bars of quarter notes up and down the C major scale, at 100 BPM, from t = 0.5 s.
std::vector<midi::Note> scale_melody() {
    const int scale[] = {60, 62, 64, 65, 67, 69, 71, 72, 71, 69, 67, 65, 64, 62};
    std::vector<int> pitches;
    for (int i = 0; i < 64; ++i)
        pitches.push_back(scale[i % 14]);
    return test::quarter_notes(pitches, 100.0, 0.5);
}

struct Gaps {
    double mean_abs = 0.0, max_abs = 0.0;
    int bars = 0;
};

/// |time gap| between the chord stroke nearest to each downbeat of bars first..16 and the
/// human's onset on that downbeat.
Gaps downbeat_gaps(const test::Performance& run, const std::vector<midi::Note>& human,
                   int first = 2) {
    Gaps g;
    const auto strokes = test::stroke_frames(run.chords);
    for (const BarReport& r : run.reports) {
        if (!r.played || r.bar < first || r.bar > 16)
            continue;
        const std::size_t downbeat = static_cast<std::size_t>((r.bar - 1) * 4);
        const double human_time = human[downbeat].on;
        double nearest = 1e9;
        for (const auto f : strokes)
            if (std::abs(f / kRate - human_time) < std::abs(nearest))
                nearest = f / kRate - human_time;
        g.mean_abs += std::abs(nearest);
        g.max_abs = std::max(g.max_abs, std::abs(nearest));
        ++g.bars;
    }
    if (g.bars > 0)
        g.mean_abs /= g.bars;
    return g;
}

Gaps follow(const HumanizeOptions& options) {
    const auto human = humanize(scale_melody(), options);
    Settings s;
    s.tempo_bpm = 100.0;
    s.model = ModelChoice::template_baseline;
    Engine engine(kRate, s, nullptr);
    const auto run = test::perform(engine, test::note_events(human, kRate),
                                   std::llround(human.back().off * kRate) + 96000);
    return downbeat_gaps(run, human);
}

TEST(Following, ASteadyHumanIsMatchedExactly) {
    HumanizeOptions o;
    o.bpm = 100.0;
    const Gaps g = follow(o);
    EXPECT_EQ(g.bars, 15); // bars 2..16
    EXPECT_LT(g.max_abs, 0.001);
}

TEST(Following, TwentyPercentDriftAndFifteenMillisecondsOfJitter) {
    HumanizeOptions o;
    o.bpm = 100.0;
    o.drift = 0.2;
    o.drift_period_bars = 8.0;
    o.jitter = 0.015;
    for (std::uint32_t seed = 1; seed <= 5; ++seed) {
        o.seed = seed;
        const Gaps g = follow(o);
        EXPECT_EQ(g.bars, 15);
        // The human's own jitter (sd 15 ms, so about 40 ms at worst over 15 bars) is what no
        // follower can predict; the tracker adds its lag behind the swinging tempo.
        EXPECT_LT(g.mean_abs, 0.035) << "seed " << seed;
        EXPECT_LT(g.max_abs, 0.110) << "seed " << seed;
    }
}

TEST(Following, ASuddenTwentyPercentAccelerationIsCaughtWithinABar) {
    HumanizeOptions o;
    o.bpm = 100.0;
    o.accelerate_at_bar = 6.5; // mid-bar, the hardest place
    o.accelerate_by = 0.2;
    const auto human = humanize(scale_melody(), o);
    Settings s;
    s.tempo_bpm = 100.0;
    s.model = ModelChoice::template_baseline;
    Engine engine(kRate, s, nullptr);
    const auto run = test::perform(engine, test::note_events(human, kRate),
                                   std::llround(human.back().off * kRate) + 96000);
    const Gaps g = downbeat_gaps(run, human, 9);
    EXPECT_EQ(g.bars, 8);
    EXPECT_LT(g.max_abs, 0.005) << "from bar 9 on the chords are back on the downbeats";
    EXPECT_NEAR(engine.tracker().bpm(), 120.0, 1.0);
}

} // namespace
} // namespace duet::accompany
