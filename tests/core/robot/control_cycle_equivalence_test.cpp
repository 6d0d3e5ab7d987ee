// The control cycle as it is now (the MPC on BoxQp, the IK's Gauss–Newton steps before KDL's LMA)
// against the cycle as it was (ALGLIB's QuickQP, LMA only) on the benchmark's take at 500 Hz:
// the same reports every cycle and the same servo targets to within a stated tolerance. And the
// IK's two paths on the cycle's own IK problems and on the IK tests' kinds of target.
#include "limiter_fixture.hpp"
#include "robot/robot_controller.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

namespace duet::robot {
namespace control_cycle_equivalence_test {

using music::Chord;

/// The benchmark's take (bench/bench_robot.cpp, BM_ControlCycle): a chord every 1.6 s cycling
/// F G Am C, cued 1 s ahead, from hovering over C; `each` sees every cycle before it runs.
template <typename Each>
void run_take(RobotController& controller, RobotController& other, long cycles, Each each) {
    const Chord chords[] = {Chord::F, Chord::G, Chord::Am, Chord::C};
    double next_sound = 1.5;
    std::size_t next_chord = 0;
    const double period = controller.settings().period;
    for (long k = 0; k < cycles; ++k) {
        const double now = static_cast<double>(k) * period;
        if (now >= next_sound - 1.0) {
            const Cue cue{chords[next_chord], next_sound};
            ASSERT_TRUE(controller.cue(cue, now));
            ASSERT_TRUE(other.cue(cue, now));
            next_chord = (next_chord + 1) % 4;
            next_sound += 1.6;
        }
        each(k, now);
    }
}

/// LMA stops with the hand turned up to a few 1e-7 rad from the target (KDL measures small
/// rotations by an arccosine, good to about 1e-8 rad; rotation errors to 5e-7 rad and joints
/// 1.5e-6 rad apart seen), inside the 1e-6 rad tolerance; the Newton steps, measuring by a
/// quaternion, stop at 1e-10. So the two agree to LMA's accuracy, and Newton's answer is at
/// least as close to the target (3e-8 rad allowed for the arccosine in the check itself).
void expect_as_accurate(const IkResult& newton, const IkResult& lma) {
    if (!newton.ok())
        return;
    EXPECT_LE(newton.position_error, std::max(lma.position_error, 1e-9));
    EXPECT_LE(newton.rotation_error, lma.rotation_error + 3e-8);
}

TEST(ControlCycleEquivalence, TheCycleCommandsWhatItDidOnQuickQpAndLma) {
    // 8 s at 500 Hz: five chords, each a switch of 1–6 white keys and a stroke. The servo
    // targets of the two controllers stay within 1e-7 rad of each other (1.5e-9 seen: QuickQP's
    // tolerance), their reports are equal every cycle, and neither trips.
    test::LimiterWorld world;
    ControllerSettings settings;
    settings.period = 0.002;
    settings.stroke_lead =
        RobotController::measure_stroke_lead(world.model, world.keyboard, settings);
    const Joints start =
        chord_hover_pose(world.kinematics, world.keyboard, Chord::C, settings.stroke.hover);
    RobotController now_cycle(world.model, world.keyboard, settings, start);
    ControllerSettings before = settings;
    before.mpc_solver = MpcSolver::QuickQp;
    before.ik_newton_iterations = 0;
    RobotController old_cycle(world.model, world.keyboard, before, start);
    double worst = 0.0, travelled = 0.0;
    Joints last = start;
    run_take(now_cycle, old_cycle, 4000, [&](long k, double now) {
        const Joints a = now_cycle.cycle(now);
        const Joints b = old_cycle.cycle(now);
        ASSERT_EQ(now_cycle.report().ik, old_cycle.report().ik) << "cycle " << k;
        ASSERT_EQ(now_cycle.report().mpc_ok, old_cycle.report().mpc_ok) << "cycle " << k;
        ASSERT_EQ(now_cycle.report().workspace_rows, old_cycle.report().workspace_rows)
            << "cycle " << k;
        ASSERT_EQ(now_cycle.report().first_step_scale, old_cycle.report().first_step_scale)
            << "cycle " << k;
        worst = std::max(worst, (a - b).cwiseAbs().maxCoeff());
        travelled += (b - last).cwiseAbs().maxCoeff();
        last = b;
    });
    EXPECT_EQ(now_cycle.limiter().fault(), SafetyFault::None);
    EXPECT_EQ(old_cycle.limiter().fault(), SafetyFault::None);
    EXPECT_GT(travelled, 1.0); // the arm moved (rad: each cycle's largest joint step, summed)
    std::cout << "control cycle: worst servo target difference " << worst << " rad\n";
    EXPECT_LT(worst, 1e-7);
}

TEST(ControlCycleEquivalence, TheCyclesIkGivesLmasAnswerToItsOwnProblems) {
    // Each cycle's IK problem (the reference one period ahead, seeded from the last command),
    // solved by Newton-first and by LMA alone: the same status, the same joints to within 1e-5
    // rad and at least LMA's accuracy, and the Newton steps take over from LMA on nearly all.
    test::LimiterWorld world;
    ControllerSettings settings;
    settings.period = 0.002;
    settings.stroke_lead =
        RobotController::measure_stroke_lead(world.model, world.keyboard, settings);
    const Joints start =
        chord_hover_pose(world.kinematics, world.keyboard, Chord::C, settings.stroke.hover);
    RobotController controller(world.model, world.keyboard, settings, start);
    RobotController twin(world.model, world.keyboard, settings, start);
    Kinematics lma(world.model);
    Kinematics::IkOptions options;
    options.newton_iterations = settings.ik_newton_iterations;
    Kinematics newton(world.model, options);
    int by_newton = 0;
    double worst = 0.0;
    run_take(controller, twin, 4000, [&](long k, double now) {
        const Pose target = controller.planner().reference(now + settings.period);
        const Joints seed = controller.limiter().position();
        const IkResult a = newton.inverse(target, seed);
        const IkResult b = lma.inverse(target, seed);
        ASSERT_EQ(a.status, b.status) << "cycle " << k;
        expect_as_accurate(a, b);
        worst = std::max(worst, (a.q - b.q).cwiseAbs().maxCoeff());
        // LMA taking over starts from the same seed, so gives LMA's joints bit for bit; so do
        // both when the hand is already on its target (they return the seed).
        by_newton += a.q != b.q;
        controller.cycle(now);
    });
    std::cout << "cycle IK: worst joint difference " << worst << " rad, " << by_newton
              << " of 4000 by Newton steps\n";
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(by_newton, 3800); // 3872 seen
}

TEST(ControlCycleEquivalence, NewtonFirstIkAgreesWithLmaOnTheIkTestsTargets) {
    // Targets from random poses, seeded up to 1 mrad, 10 mrad and 50 mrad a joint away
    // (inverse_kinematics_test's round trips), an unreachable one, and one whose solution lies
    // outside the joint limits: the same status every time.
    const RobotModel model = test::load_ur5();
    Kinematics lma(model);
    Kinematics::IkOptions options;
    options.newton_iterations = 8;
    Kinematics newton(model, options);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
    int compared = 0;
    for (int n = 0; n < 300; ++n) {
        Joints q;
        q << in(-3.0, 3.0), in(-2.6, -0.5), in(0.5, 2.6), in(-3.0, 3.0), in(0.4, 2.7),
            in(-3.0, 3.0);
        const double size = n < 100 ? 0.001 : n < 200 ? 0.01 : 0.05;
        Joints seed = q;
        for (int i = 0; i < kJointCount; ++i)
            seed(i) += in(-size, size);
        const IkResult a = newton.inverse(lma.hand(q), seed);
        const IkResult b = lma.inverse(lma.hand(q), seed);
        ASSERT_EQ(a.status, b.status) << "pose " << n;
        if (!a.ok())
            continue;
        expect_as_accurate(a, b);
        // Away from singularities (the Jacobian's smallest singular value at least 0.02, as in
        // inverse_kinematics_test.cpp) both find the solution on the seed's branch. Near one, a
        // seed 0.05 rad off may lie nearer another (one of these poses: 0.31 rad apart, both
        // converged); the control cycle's seed is a period away, and only its status is used.
        const Jacobian j = lma.jacobian(q);
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(j.transpose() * j);
        if (std::sqrt(std::max(0.0, eigen.eigenvalues()(0))) < 0.02)
            continue;
        EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-5) << "pose " << n;
        ++compared;
    }
    EXPECT_GT(compared, 200);

    Pose far = Pose::Identity();
    far.translation() << 2.0, 0.0, 0.5;
    EXPECT_EQ(newton.inverse(far, test::hands_down_pose()).status, IkStatus::NotConverged);
    Joints beyond = test::hands_down_pose();
    beyond(0) = 6.35; // beyond +2π: Newton reaches it, outside the limits, and LMA decides
    Joints seed = beyond;
    seed(0) = 6.25;
    const IkResult r = newton.inverse(lma.hand(beyond), seed);
    EXPECT_EQ(r.status, IkStatus::OutsideLimits);
    EXPECT_EQ(r.q, lma.inverse(lma.hand(beyond), seed).q);
}

} // namespace control_cycle_equivalence_test
} // namespace duet::robot
