// End to end: each bundled melody accompanied offline by the real engine, its cue stream decoded
// into chords and played by the robot's control loop (planner, IK, MPC, limiter) on the simulated
// arm. Every planned chord must sound, on time, with no limit broken.
#include "limiter_fixture.hpp"
#include "music/chord.hpp"
#include "rendered_take.hpp"
#include "robot/take_simulation.hpp"
#include "support/paths.hpp"

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet::robot {
namespace {

using music::Chord;

class TakeSimulationTest : public ::testing::TestWithParam<std::string> {
protected:
    test::LimiterWorld world;
};

// The bound: the stroke lead is measured once, on the benchmark chord from rest (RobotController
// measures it with the same simulated arm), so a stroke that starts from rest over any chord
// sounds within about 0.2 ms of its time (the chord's place on the keyboard changes the arm's
// geometry a little). The worst case is a stroke right after the longest switch (G <-> F, 6 white
// keys) at the shortest lead: the move then runs the base and wrist 3 at the MPC's speed bound,
// and what is left of that when the stroke starts makes the lowest finger sound up to 3.3 ms
// early at 500 Hz (2.8 ms for G F G below; 0.3 ms at 125 Hz; measured). 5 ms covers that and is
// still far below what a listener hears (the paper's best mean keystroke error is 32 ms).
constexpr double kContactBound = 0.005;

void expect_played(const Take& take, const TakeSimulation& sim, const std::string& what) {
    ASSERT_FALSE(take.cues.empty()) << what;
    EXPECT_EQ(sim.fault, SafetyFault::None)
        << what << ": " << describe(sim.fault) << " at " << sim.fault_time << " s";
    EXPECT_EQ(sim.violations, 0) << what << ": "
                                 << (sim.first_violation ? sim.first_violation->what : "");
    EXPECT_EQ(sim.dropped_cues, 0) << what;
    EXPECT_EQ(sim.late_strokes, 0) << what;
    ASSERT_EQ(sim.strokes.size(), take.cues.size()) << what;
    // The cues ask for exactly the chords of the chord stream, lead later.
    ASSERT_EQ(sim.strokes.size(), take.chord_onsets.size()) << what;
    for (std::size_t i = 0; i < sim.strokes.size(); ++i) {
        const StrokeOutcome& o = sim.strokes[i];
        EXPECT_NEAR(o.plan.intended, take.chord_onsets[i], 1e-4) << what << " stroke " << i;
        EXPECT_TRUE(o.all_sounded)
            << what << " stroke " << i << " (" << music::name(o.plan.chord) << ")";
        ASSERT_TRUE(o.error.has_value()) << what << " stroke " << i;
        EXPECT_LT(std::abs(*o.error), kContactBound)
            << what << " stroke " << i << " (" << music::name(o.plan.chord) << ")";
        for (std::size_t f = 0; f < 3; ++f) {
            if (o.sounded[f]) {
                EXPECT_LT(std::abs(*o.sounded[f] - o.plan.intended), kContactBound)
                    << what << " stroke " << i << " finger " << f;
            }
        }
    }
    EXPECT_EQ(sim.strokes_sounded, static_cast<int>(sim.strokes.size())) << what;
    EXPECT_EQ(sim.stray_notes, 0) << what;
    ASSERT_TRUE(sim.max_abs_error.has_value());
    EXPECT_LT(*sim.max_abs_error, kContactBound);
}

/// The lead the accompanist must use for this controller (stroke lead + longest switch), rounded
/// up to a millisecond.
double lead_for(const test::LimiterWorld& w, const ControllerSettings& s) {
    const TakeSimulation probe = simulate_take(w.model, w.keyboard, {}, s);
    return std::ceil(probe.required_lead * 1000.0) / 1000.0;
}

TEST_P(TakeSimulationTest, EveryChordSoundsOnTimeAt125Hz) {
    ControllerSettings s;
    s.period = 0.008;
    s.stroke_lead = RobotController::measure_stroke_lead(world.model, world.keyboard, s);
    const double lead = lead_for(world, s);
    ASSERT_LE(lead, 1.0); // the accompanist's largest lead
    const Take take = render(GetParam(), lead);
    const TakeSimulation sim = simulate_take(world.model, world.keyboard, take.cues, s);
    expect_played(take, sim, GetParam() + " at 125 Hz");
}

INSTANTIATE_TEST_SUITE_P(BundledMelodies, TakeSimulationTest,
                         ::testing::Values("ode_to_joy", "twinkle_twinkle", "frere_jacques",
                                           "jingle_bells"));

TEST(TakeSimulation, JingleBellsSoundsOnTimeAt500Hz) {
    // Its first six strokes: C C C C F C, two switches of three keys each way.
    test::LimiterWorld world;
    ControllerSettings s;
    s.period = 0.002;
    s.stroke_lead = RobotController::measure_stroke_lead(world.model, world.keyboard, s);
    const double lead = lead_for(world, s);
    const Take take = first_strokes(render("jingle_bells", lead), 6);
    ASSERT_EQ(take.cues.size(), 6u);
    ASSERT_EQ(take.cues[4].cue.chord, Chord::F);
    const TakeSimulation sim = simulate_take(world.model, world.keyboard, take.cues, s);
    expect_played(take, sim, "jingle_bells at 500 Hz");
}

TEST(TakeSimulation, LongestSwitchesAtTheShortestLeadStayOnTimeAt500Hz) {
    // G -> F -> G: two 6-key switches, each in the shortest window the required lead leaves.
    test::LimiterWorld world;
    ControllerSettings s;
    s.period = 0.002;
    s.stroke_lead = RobotController::measure_stroke_lead(world.model, world.keyboard, s);
    const double lead = lead_for(world, s);
    Take take;
    const Chord chords[] = {Chord::G, Chord::F, Chord::G};
    for (int i = 0; i < 3; ++i) {
        const double t = 1.5 + 2.0 * i;
        take.cues.push_back({t - lead, {chords[i], t}});
        take.chord_onsets.push_back(t);
    }
    const TakeSimulation sim = simulate_take(world.model, world.keyboard, take.cues, s);
    expect_played(take, sim, "G F G at 500 Hz");
    ASSERT_EQ(sim.strokes.size(), 3u);
    EXPECT_EQ(std::abs(sim.strokes[1].plan.move.keys), 6);
    EXPECT_EQ(std::abs(sim.strokes[2].plan.move.keys), 6);
}

TEST(TakeSimulation, AFastSwitchBorrowingFromTheStrokeBeforeSoundsAt500Hz) {
    // The LSTM's Jingle Bells, bars 9-11 (the steady render, lead 0.970 s): Am, Am 0.625 s later,
    // then F 1.125 s after that. The F's window from the Am stroke's end is shorter than a 5-key
    // switch at its quickest, so the move borrows from the Am stroke and runs at the limits. With
    // ten 2 ms steps of preview the hand lagged it, overshot F, and the F stroke tripped the
    // limiter's box; the default horizon at 500 Hz (20 steps, 40 ms) follows it.
    test::LimiterWorld world;
    ControllerSettings s;
    s.period = 0.002;
    s.stroke_lead = RobotController::measure_stroke_lead(world.model, world.keyboard, s);
    Take take;
    const std::pair<Chord, double> strokes[] = {
        {Chord::F, 2.0}, {Chord::Am, 3.375}, {Chord::Am, 4.0}, {Chord::F, 5.125}, {Chord::F, 6.0}};
    for (const auto& [chord, t] : strokes) {
        take.cues.push_back({t - 0.97, {chord, t}});
        take.chord_onsets.push_back(t);
    }
    const TakeSimulation sim = simulate_take(world.model, world.keyboard, take.cues, s);
    expect_played(take, sim, "Am Am F at 500 Hz");
    ASSERT_EQ(sim.strokes.size(), 5u);
    EXPECT_EQ(std::abs(sim.strokes[3].plan.move.keys), 5);
    EXPECT_GT(sim.strokes[3].plan.move.zeta, 0.0); // it borrows from the Am stroke
}

TEST(TakeSimulation, ShortLeadMakesStrokesLateButNeverUnsafe) {
    // Cued only 0.1 s ahead, no stroke can sound in time (its own lead is about 0.3 s): every one
    // is planned late, sounds late by about the difference, and nothing breaks a limit.
    test::LimiterWorld world;
    ControllerSettings s;
    const Take take = first_strokes(render("ode_to_joy", 0.1), 4);
    const TakeSimulation sim = simulate_take(world.model, world.keyboard, take.cues, s);
    EXPECT_EQ(sim.fault, SafetyFault::None);
    EXPECT_EQ(sim.violations, 0);
    ASSERT_FALSE(sim.strokes.empty());
    EXPECT_EQ(sim.late_strokes, static_cast<int>(sim.strokes.size()));
    for (const StrokeOutcome& o : sim.strokes) {
        EXPECT_TRUE(o.all_sounded);
        ASSERT_TRUE(o.error.has_value());
        // At least the missing lead late (a chord switch can add its own time).
        EXPECT_GT(*o.error, sim.stroke_lead - 0.1 - kContactBound);
    }
}

} // namespace
} // namespace duet::robot
