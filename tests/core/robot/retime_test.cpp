// MotionPlanner::retime: a stroke's time settled after its chord. Cases worked by hand on the
// planner's own rules (a stroke starts stroke_lead before it sounds; a move fills its window less
// arrive_early, at least its shortest time), and a property: whatever is retimed, the reference
// the controller has already looked at (before frozen_until) never changes.
#include "limiter_fixture.hpp"
#include "robot/motion_planner.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace duet::robot {
namespace {

struct Planning {
    test::LimiterWorld world;
    StrokeSettings stroke;
    StrokeProfile profile;
    PlannerTiming timing;
    MotionPlanner planner{world.keyboard, profile, stroke, timing, music::Chord::C};

    double shortest(int keys) const {
        return shortest_switch(keys * world.keyboard.geometry().white_key_width, timing.switching);
    }
};

TEST(Retime, ALaterTimeMovesTheStrokeLater) {
    Planning p;
    ASSERT_TRUE(p.planner.cue({music::Chord::C, 2.0}, 1.0));
    EXPECT_NEAR(p.planner.stroke(0).start, 2.0 - 0.255, 1e-12);
    EXPECT_EQ(p.planner.retime(2.0, 2.05, 1.5), RetimeResult::moved);
    EXPECT_NEAR(p.planner.stroke(0).start, 2.05 - 0.255, 1e-12);
    EXPECT_NEAR(p.planner.stroke(0).intended, 2.05, 1e-12);
    EXPECT_FALSE(p.planner.stroke(0).late);
    // Named by its new time from now on; a time 19 ms off still names it, 25 ms off does not.
    EXPECT_EQ(p.planner.retime(2.0, 2.1, 1.5), RetimeResult::unknown);
    EXPECT_EQ(p.planner.retime(2.069, 2.04, 1.5), RetimeResult::moved);
    EXPECT_NEAR(p.planner.stroke(0).start, 2.04 - 0.255, 1e-12);
    EXPECT_EQ(p.planner.retime(2.065, 2.0, 1.5), RetimeResult::unknown);
}

TEST(Retime, ARetimeNamesTheNearestStroke) {
    Planning p;
    ASSERT_TRUE(p.planner.cue({music::Chord::C, 2.0}, 1.0));
    ASSERT_TRUE(p.planner.cue({music::Chord::C, 2.03}, 1.0)); // overlaps: planned after the first
    // 2.018 is within 20 ms of both; it names the one due at 2.03.
    EXPECT_EQ(p.planner.retime(2.018, 2.9, 1.5), RetimeResult::moved);
    EXPECT_NEAR(p.planner.stroke(0).intended, 2.0, 1e-12);
    EXPECT_NEAR(p.planner.stroke(1).intended, 2.9, 1e-12);
}

TEST(Retime, AStrokeUnderWayOrWithinThePreviewKeepsItsTime) {
    Planning p;
    ASSERT_TRUE(p.planner.cue({music::Chord::C, 2.0}, 1.0));
    // It starts at 1.745: frozen from 1.8 on, it is too late.
    EXPECT_EQ(p.planner.retime(2.0, 2.1, 1.8), RetimeResult::too_late);
    EXPECT_NEAR(p.planner.stroke(0).start, 1.745, 1e-12);
    // Earlier than the frozen reference allows: as early as that.
    EXPECT_EQ(p.planner.retime(2.0, 1.9, 1.7), RetimeResult::moved_partly);
    EXPECT_NEAR(p.planner.stroke(0).start, 1.7, 1e-12);
    EXPECT_NEAR(p.planner.stroke(0).delay, 1.7 - (1.9 - 0.255), 1e-12);
}

TEST(Retime, AMoveEndsEarlySoThatTheStrokeCanComeForward) {
    Planning p;
    // C to F, three white keys, cued 1 s ahead: the move fills [1.0, 1.745] less 0.1 s.
    ASSERT_TRUE(p.planner.cue({music::Chord::F, 2.0}, 1.0));
    const PlannedStroke& s = p.planner.stroke(0);
    ASSERT_EQ(s.move.keys, 3);
    EXPECT_NEAR(s.move_start, 1.0, 1e-12);
    EXPECT_NEAR(s.move.duration, 0.745 - 0.1, 1e-12);
    ASSERT_GT(0.645, p.shortest(3));
    // The move is under way at 1.2: it keeps its course, and the stroke may come up to its end,
    // 1.645, forward; 60 ms is within that.
    EXPECT_EQ(p.planner.retime(2.0, 1.94, 1.2), RetimeResult::moved);
    EXPECT_NEAR(p.planner.stroke(0).start, 1.94 - 0.255, 1e-12);
    EXPECT_NEAR(p.planner.stroke(0).move.duration, 0.645, 1e-12);
    // 150 ms earlier than first asked is beyond it: the stroke waits for the move's end.
    EXPECT_EQ(p.planner.retime(1.94, 1.85, 1.2), RetimeResult::moved_partly);
    EXPECT_NEAR(p.planner.stroke(0).start, 1.645, 1e-12);
    // Before its move has begun, the move itself is planned again: [1.0, 1.595] less 0.1 s, but
    // at least its shortest time.
    Planning q;
    ASSERT_TRUE(q.planner.cue({music::Chord::F, 2.0}, 1.0));
    EXPECT_EQ(q.planner.retime(2.0, 1.85, 0.9), RetimeResult::moved);
    EXPECT_NEAR(q.planner.stroke(0).start, 1.595, 1e-12);
    EXPECT_NEAR(q.planner.stroke(0).move.duration, std::max(0.595 - 0.1, q.shortest(3)), 1e-12);
}

TEST(Retime, TheStrokesAfterItArePlannedAgainBehindIt) {
    Planning p;
    ASSERT_TRUE(p.planner.cue({music::Chord::C, 2.0}, 1.0));
    ASSERT_TRUE(p.planner.cue({music::Chord::G, 3.0}, 1.5));
    const double g_start = p.planner.stroke(1).start;
    EXPECT_NEAR(g_start, 3.0 - 0.255, 1e-12);
    // The C stroke 0.5 s later: it now ends (a stroke lasts about 0.6 s) after G's stroke would
    // have started, so G waits for it and for its move, which starts no earlier than C's stroke.
    EXPECT_EQ(p.planner.retime(2.0, 2.5, 1.2), RetimeResult::moved);
    const PlannedStroke& c = p.planner.stroke(0);
    const PlannedStroke& g = p.planner.stroke(1);
    EXPECT_NEAR(c.start, 2.245, 1e-12);
    EXPECT_GE(g.start, c.end - 1e-12);
    EXPECT_GE(g.move_start, c.start);
    EXPECT_GE(g.start, g.move_start + g.move.duration - 1e-12);
    EXPECT_NEAR(g.intended, 3.0, 1e-12);
    EXPECT_NEAR(g.arrival, 1.5, 1e-12);
    EXPECT_EQ(g.move.keys, p.world.keyboard.root_offset(music::Chord::G) -
                               p.world.keyboard.root_offset(music::Chord::C));
}

TEST(Retime, NothingBeforeTheFrozenTimeChangesWhateverIsRetimed) {
    std::mt19937 rng(1221);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> chord(0, music::kChordCount - 1);
    int moved = 0;
    for (int take = 0; take < 40; ++take) {
        Planning p;
        double arrival = 0.0;
        double frozen = 0.0;
        for (int i = 0; i < 30; ++i) {
            arrival += 0.1 + 0.5 * unit(rng);
            const music::Chord c = music::kAllChords[static_cast<std::size_t>(chord(rng))];
            p.planner.forget_before(arrival);
            p.planner.cue({c, arrival + 0.4 + 0.8 * unit(rng)}, arrival);
            // A retime of a stroke still planned, a little after the cue, frozen 88 ms on.
            const double now = arrival + 0.05;
            frozen = now + 0.088;
            const std::size_t n = p.planner.planned();
            const PlannedStroke named = p.planner.stroke(static_cast<std::size_t>(
                std::min<double>(n - 1, std::floor(unit(rng) * static_cast<double>(n)))));
            std::array<double, 90> along{}, lift{};
            for (std::size_t k = 0; k < along.size(); ++k) {
                along[k] = p.planner.along(now + 0.001 * static_cast<double>(k));
                lift[k] = p.planner.lift(now + 0.001 * static_cast<double>(k));
            }
            const RetimeResult r =
                p.planner.retime(named.intended, named.intended + 0.3 * (unit(rng) - 0.5), frozen);
            moved += r == RetimeResult::moved || r == RetimeResult::moved_partly;
            for (std::size_t k = 0; k < along.size(); ++k) {
                const double t = now + 0.001 * static_cast<double>(k);
                if (t >= frozen)
                    break;
                ASSERT_DOUBLE_EQ(p.planner.along(t), along[k]) << "take " << take << " t " << t;
                ASSERT_DOUBLE_EQ(p.planner.lift(t), lift[k]) << "take " << take << " t " << t;
            }
            // Strokes stay in order, none overlapping the one before, each after its move.
            for (std::size_t k = 1; k < p.planner.planned(); ++k) {
                ASSERT_GE(p.planner.stroke(k).start, p.planner.stroke(k - 1).end - 1e-12);
                const PlannedStroke& s = p.planner.stroke(k);
                if (s.move.keys != 0) {
                    ASSERT_GE(s.start, s.move_start + s.move.duration - 1e-12);
                }
            }
        }
    }
    EXPECT_GT(moved, 200); // most retimes could move their stroke
}

} // namespace
} // namespace duet::robot
