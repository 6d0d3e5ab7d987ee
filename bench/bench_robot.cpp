// The robot's per-period work at 500 Hz (e-Series): forward kinematics, inverse kinematics seeded
// from the last pose (KDL's LMA, and Gauss–Newton steps first as the control cycle runs it), the
// safety limiter, one supervisory MPC solve (on BoxQp, and on ALGLIB's QuickQP as it was), and
// the whole control cycle (RobotController: planner → IK → MPC → limiter, with cues, strokes and
// chord switches). The cycle benchmark reports its median and 99th percentile as counters.
#include "robot/chord_switch.hpp"
#include "robot/keyboard.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_controller.hpp"
#include "robot/safety_limiter.hpp"
#include "robot/stroke.hpp"
#include "robot/supervisory_mpc.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include <benchmark/benchmark.h>

namespace {

using namespace duet::robot;

RobotModel ur5() {
    return RobotModel::from_file(std::filesystem::path(DUET_SOURCE_DIR) /
                                 "resources/robot/ur5.urdf");
}

Joints hands_down() {
    Joints q;
    q << 0.0, -1.9, 1.9, -1.57, -1.5708, 0.0;
    return q;
}

struct World {
    RobotModel model = ur5();
    Kinematics kinematics{model};
    Keyboard keyboard{calibration(), kinematics};
    static KeyboardCalibration calibration() {
        KeyboardCalibration c;
        c.reference_pose = hands_down();
        return c;
    }
    Joints hover(duet::music::Chord c) {
        return kinematics.inverse(keyboard.chord_hand_pose(c, StrokeSettings{}.hover), hands_down())
            .q;
    }
};

void BM_Fingertips(benchmark::State& state) {
    World w;
    Joints q = hands_down();
    for (auto _ : state) {
        q(0) += 1e-9;
        benchmark::DoNotOptimize(w.kinematics.fingertips(q));
    }
}
BENCHMARK(BM_Fingertips);

void BM_InverseKinematicsSmallMove(benchmark::State& state) {
    // Argument 0: KDL's LMA only; otherwise that many Gauss–Newton steps first (the cycle's 8).
    World w;
    Kinematics::IkOptions options;
    options.newton_iterations = static_cast<int>(state.range(0));
    Kinematics kinematics(w.model, options);
    const Joints q = w.hover(duet::music::Chord::C);
    Pose target = kinematics.hand(q);
    target.translation().x() += 0.0005; // a period's worth of motion at 0.25 m/s
    for (auto _ : state)
        benchmark::DoNotOptimize(kinematics.inverse(target, q));
}
BENCHMARK(BM_InverseKinematicsSmallMove)->Arg(0)->Arg(8);

void BM_SafetyLimiterCommand(benchmark::State& state) {
    World w;
    const SafetyLimits limits = rehearsal_limits(w.model, w.keyboard, 0.002);
    const Joints start = w.hover(duet::music::Chord::C);
    SafetyLimiter limiter(w.model, limits, start);
    Joints target = start;
    double sign = 1.0;
    for (auto _ : state) {
        target(5) += sign * 1e-5; // wrist 3 back and forth, well inside the limits
        sign = -sign;
        benchmark::DoNotOptimize(limiter.command(target));
    }
    if (limiter.fault() != SafetyFault::None)
        state.SkipWithError("the limiter tripped");
}
BENCHMARK(BM_SafetyLimiterCommand);

void BM_SafetyLimiterMoving(benchmark::State& state) {
    // Wrist 3 swinging ±1 rad at 0.5 rad/s peak: every command has a braking segment to check.
    World w;
    constexpr double period = 0.002;
    const SafetyLimits limits = rehearsal_limits(w.model, w.keyboard, period);
    const Joints start = w.hover(duet::music::Chord::C);
    std::vector<Joints> targets;
    for (int k = 0; k < 12566; ++k) { // one period of 4π s
        Joints q = start;
        q(5) += 1.0 - std::cos(0.5 * k * period);
        targets.push_back(q);
    }
    SafetyLimiter limiter(w.model, limits, start);
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(limiter.command(targets[k]));
        k = (k + 1) % targets.size();
    }
    if (limiter.fault() != SafetyFault::None)
        state.SkipWithError("the limiter tripped");
}
BENCHMARK(BM_SafetyLimiterMoving);

void BM_SupervisoryMpcSolve(benchmark::State& state) {
    // One QP (horizon 10, 60 velocities) tracking a reference moving 0.1 m/s along the keyboard.
    // Argument 0: BoxQp, 1: ALGLIB's QuickQP.
    World w;
    constexpr double period = 0.002;
    const SafetyLimits limits = rehearsal_limits(w.model, w.keyboard, period);
    MpcSettings settings = mpc_settings(limits);
    settings.solver = state.range(0) == 0 ? MpcSolver::ActiveSet : MpcSolver::QuickQp;
    SupervisoryMpc mpc(w.model, settings);
    const Joints q = w.hover(duet::music::Chord::C);
    std::vector<Pose> refs(10, w.kinematics.hand(q));
    const Eigen::Vector3d along = w.keyboard.frame().linear().col(0);
    for (std::size_t k = 0; k < refs.size(); ++k)
        refs[k].translation() += along * (0.1 * period * static_cast<double>(k + 1));
    for (auto _ : state)
        benchmark::DoNotOptimize(mpc.solve(q, Joints::Zero(), refs));
}
BENCHMARK(BM_SupervisoryMpcSolve)->Arg(0)->Arg(1);

void BM_ControlCycle(benchmark::State& state) {
    // The whole cycle at 500 Hz: planner (cues, strokes, chord switches) → IK → MPC → limiter. A
    // chord every 1.6 s, cycling C F G Am (moves of 3, 6, 1 and 2 white keys), cued 1 s ahead.
    World w;
    ControllerSettings settings;
    settings.period = 0.002;
    settings.stroke_lead = RobotController::measure_stroke_lead(w.model, w.keyboard, settings);
    const Joints start =
        chord_hover_pose(w.kinematics, w.keyboard, duet::music::Chord::C, settings.stroke.hover);
    RobotController controller(w.model, w.keyboard, settings, start);
    const duet::music::Chord chords[] = {duet::music::Chord::F, duet::music::Chord::G,
                                         duet::music::Chord::Am, duet::music::Chord::C};
    std::vector<double> micros;
    micros.reserve(1 << 20);
    long k = 0;
    double next_sound = 1.5;
    std::size_t next_chord = 0;
    for (auto _ : state) {
        const double now = static_cast<double>(k++) * settings.period;
        const auto begin = std::chrono::steady_clock::now();
        if (now >= next_sound - 1.0) {
            controller.cue({chords[next_chord], next_sound}, now);
            next_chord = (next_chord + 1) % 4;
            next_sound += 1.6;
        }
        benchmark::DoNotOptimize(controller.cycle(now));
        const auto end = std::chrono::steady_clock::now();
        if (micros.size() < micros.capacity())
            micros.push_back(std::chrono::duration<double, std::micro>(end - begin).count());
    }
    if (controller.limiter().fault() != SafetyFault::None)
        state.SkipWithError("the limiter tripped");
    std::sort(micros.begin(), micros.end());
    if (!micros.empty()) {
        state.counters["median_us"] = micros[micros.size() / 2];
        state.counters["p99_us"] = micros[micros.size() * 99 / 100];
        state.counters["max_us"] = micros.back();
    }
}
BENCHMARK(BM_ControlCycle)->Iterations(20000);

} // namespace
