#pragma once

#include "robot/joints.hpp"
#include "robot/keyboard.hpp"
#include "robot/kinematics.hpp"
#include "robot/motion_planner.hpp"
#include "robot/safety_limiter.hpp"
#include "robot/simulated_arm.hpp"
#include "robot/stroke.hpp"
#include "robot/supervisory_mpc.hpp"

#include <optional>
#include <vector>

namespace duet::robot {

struct ControllerSettings {
    double period = 0.008; ///< s between servo targets: 0.008 (CB3, 125 Hz) or 0.002 (500 Hz)
    StrokeSettings stroke;
    MatsuokaParameters oscillator;
    SwitchLimits switching;
    /// MPC steps of one period each; 0: default_horizon(period)
    int horizon = 0;
    double tracking_weight = 1.0;                ///< MPC w1
    double effort_weight = 1e-10;                ///< MPC w2
    double acceleration_weight = 1e-10;          ///< MPC w3
    MpcSolver mpc_solver = MpcSolver::ActiveSet; ///< the MPC's QP solver
    /// Gauss–Newton steps the cycle's IK tries before KDL's LMA (Kinematics::IkOptions; 0: LMA
    /// only): its target, the reference one period ahead, is close to its seed, the last command.
    int ik_newton_iterations = 8;
    ServoSettings servo; ///< the arm's servoj settings (period taken from `period`)
    /// s from a stroke's start to its note: nullopt measures it once at construction, by running
    /// a stroke through this controller and a SimulatedArm with `servo`.
    std::optional<double> stroke_lead;
    /// The limiter's limits; nullopt: rehearsal_limits() for the keyboard at `period`.
    std::optional<SafetyLimits> limits;
};

/// The MPC's horizon for a control period: at least 10 steps and 40 ms ahead (10 at 125 Hz, 20 at
/// 500 Hz). Ten steps of 2 ms preview too little of a fast chord switch: the hand lagged it by
/// 8 mm and overshot by 3 mm, and a stroke right after such a switch tripped the limiter's box.
int default_horizon(double period) noexcept;

/// What one control cycle did.
struct CycleReport {
    IkStatus ik = IkStatus::Converged;
    bool mpc_ok = true;
    int workspace_rows = 0;
    double first_step_scale = 1.0;
};

/// The joints hovering `hover` above the chord's key tops (IK from the calibration's pose).
/// Throws std::runtime_error when no solution is found.
Joints chord_hover_pose(Kinematics& kinematics, const Keyboard& keyboard, music::Chord chord,
                        double hover);

/// The robot's control loop, the same live and offline: each period the planner's Cartesian
/// reference over the MPC's horizon → inverse kinematics of its first step, seeded from the last
/// command (a reference the arm cannot reach trips the limiter) → the supervisory MPC from the
/// last command and velocity → q + v_0 T → the safety limiter → the servo target. Cues go to the
/// planner whenever they arrive. The cycle did not allocate in the benchmark's take (19,900 cycles
/// after the first 100, counted with an interposed malloc), but KDL's LMA does when it takes over
/// the IK (about 37 blocks a call), as ALGLIB's QuickQP does when chosen, so the cycle runs on the
/// robot's control thread; it never throws, locks or does I/O.
class RobotController {
public:
    /// Starts at `start` (the limiter holds it) with the hand's reference over `start_chord`.
    /// Throws std::invalid_argument for unusable settings, std::runtime_error when the stroke
    /// lead must be measured and the simulated stroke sounds no note.
    RobotController(const RobotModel& model, const Keyboard& keyboard,
                    const ControllerSettings& settings, const Joints& start,
                    music::Chord start_chord = music::Chord::C);
    RobotController(const RobotController&) = delete; // the planner points into it
    RobotController& operator=(const RobotController&) = delete;

    /// A cue arrived at `now` (the planner plans its stroke). False when it was dropped.
    bool cue(const Cue& cue, double now) noexcept;
    /// A new sound time for the stroke due at `intended`, at `now` (MotionPlanner::retime):
    /// nothing the next cycle's MPC horizon looks at changes.
    RetimeResult retime(double intended, double sound_time, double now) noexcept;
    /// The cycle at time `now`: the target for now + period.
    const Joints& cycle(double now) noexcept;
    /// Stops the arm (the limiter's smooth stop) and latches `fault`.
    void trip(SafetyFault fault) noexcept { limiter_.trip(fault); }

    const MotionPlanner& planner() const noexcept { return planner_; }
    const SafetyLimiter& limiter() const noexcept { return limiter_; }
    const CycleReport& report() const noexcept { return report_; }
    const ControllerSettings& settings() const noexcept { return settings_; }
    double stroke_lead() const noexcept { return planner_.timing().stroke_lead; }
    /// The cue lead the accompanist must use: MotionPlanner::required_lead() plus a period (a cue
    /// is seen at the first cycle after it arrives).
    double required_lead() const noexcept { return planner_.required_lead() + settings_.period; }

    /// Measures the stroke lead: a stroke over the benchmark chord, from its hover pose, through
    /// a controller (given lead 0) and a SimulatedArm following it; the first note-on's time from
    /// the stroke's start. Throws std::runtime_error when no note sounds.
    static double measure_stroke_lead(const RobotModel& model, const Keyboard& keyboard,
                                      ControllerSettings settings);

private:
    ControllerSettings settings_;
    StrokeProfile profile_;
    Kinematics kinematics_;
    MotionPlanner planner_;
    SupervisoryMpc mpc_;
    SafetyLimiter limiter_;
    std::vector<Pose> references_;
    CycleReport report_;
};

} // namespace duet::robot
