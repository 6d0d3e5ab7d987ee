#pragma once

#include "robot/joints.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "robot/safety_limits.hpp"

#include <memory>
#include <optional>
#include <span>
#include <string>

namespace duet::robot {

/// The supervisory MPC's problem (the paper's Eqs. 20–24 as Duet reads them): over a horizon of N
/// steps of dt, choose joint velocities v_0 … v_{N−1} that minimise
///     w1 Σ_{k=1..N} ‖x_k − x*_k‖² + w2 Σ_{k=0..N−1} ‖v_k‖² + w3 Σ_{k=0..N−1} ‖(v_k − v_{k−1})/dt‖²
/// with x the task: the middle fingertip's position and the hand's orientation (a rotation vector
/// scaled by `rotation_scale` metres per radian), predicted by x_{k+1} = x_k + J(q) v_k dt with
/// the Jacobian at the current pose, and v_{−1} the velocity already commanded; subject to
/// |v_k| <= max_velocity, the first step within max_acceleration · dt of v_{−1}, and every
/// fingertip inside the workspace box at every step. The w3 term is Duet's addition to the paper's
/// cost: with the acceleration bounded on the first step only (QuickQP takes boxes, and the later
/// steps' accelerations are differences), a plan that assumes it can change speed at will from
/// step 2 on oscillates after a speed bound saturates; the term makes it plan within reach.
/// How the MPC solves its QP.
enum class MpcSolver : std::uint8_t {
    ActiveSet, ///< BoxQp (box_qp.hpp), Duet's dense active-set solver: the default
    QuickQp, ///< ALGLIB's QuickQP, as the MPC was first solved: the reference it is tested against
};

struct MpcSettings {
    int horizon = 10;                   ///< N
    double step = 0.008;                ///< dt, s (the servo period)
    double tracking_weight = 1.0;       ///< w1, per m²
    double effort_weight = 1e-10;       ///< w2, per (rad/s)²
    double acceleration_weight = 1e-10; ///< w3, per (rad/s²)²
    double rotation_scale = 0.1;        ///< m per rad of orientation error
    Joints max_velocity;                ///< rad/s
    Joints max_acceleration;            ///< rad/s², on the first step (infinity: none)
    Pose box_frame = Pose::Identity();  ///< the workspace box's frame (the keyboard frame)
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero();
    Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
    double box_margin = 0.0005; ///< m the planned fingertips keep inside the box
    MpcSolver solver = MpcSolver::ActiveSet;

    /// Why the MPC cannot use these settings (horizon outside 1..50, a step outside 0.5..20 ms,
    /// w1, w2 not positive or w3 negative, a bound not finite or not positive, an empty box);
    /// nullopt if usable.
    std::optional<std::string> problem() const;
};

/// The settings that keep the MPC inside the safety limiter's limits: `margin` of its velocity
/// and acceleration limits, its box, its period as the step.
MpcSettings mpc_settings(const SafetyLimits& limits, int horizon = 10, double margin = 0.95);

struct MpcResult {
    bool ok = false;                  ///< false: the solver failed; `velocity` is then zero
    Joints velocity = Joints::Zero(); ///< v_0, rad/s: the command is q + v_0 dt
    Joints next = Joints::Zero();     ///< q + v_0 dt
    double cost = 0.0;                ///< the objective at the solution (linearised prediction)
    int workspace_rows = 0;           ///< fingertip coordinates held at the box by the active set
    int resolves = 0;                 ///< QP solves beyond the first (workspace active-set rounds)
    double first_step_scale = 1.0;    ///< < 1 when v_0 was shortened to keep the box by FK
};

/// The supervisory MPC, solved each control cycle as a dense QP in the 6N velocities with box
/// constraints, by BoxQp (box_qp.hpp; MpcSettings::solver can choose ALGLIB's QuickQP, the solver
/// it had first, which gives the same answers about five times slower). The speed (and first-step
/// acceleration) bounds are the QP's boxes; the workspace box enters by an active set of quadratic
/// penalties, each pinning a predicted fingertip coordinate that left the box (less the margin) to
/// the box's face, re-solved at most `kMaxResolves` times, each round from the last one's solution;
/// finally v_0 is shortened (halving, down to zero) until every fingertip at q + v_0 dt is inside
/// the box by forward kinematics. The solver's state and every matrix are allocated once, at
/// construction (ALGLIB's QuickQP still allocates now and then inside a solve: 14 blocks in 100
/// solves after the first, counted with an interposed malloc, docs/robot-motion.md); the MPC
/// belongs on the robot's control thread, not an audio thread. noexcept: a solver error gives
/// ok = false.
class SupervisoryMpc {
public:
    static constexpr int kMaxResolves = 3;

    /// Throws std::invalid_argument when settings.problem().
    SupervisoryMpc(const RobotModel& model, const MpcSettings& settings);
    ~SupervisoryMpc();
    SupervisoryMpc(SupervisoryMpc&&) noexcept;
    SupervisoryMpc& operator=(SupervisoryMpc&&) noexcept;
    SupervisoryMpc(const SupervisoryMpc&) = delete;
    SupervisoryMpc& operator=(const SupervisoryMpc&) = delete;

    /// One solve from joints `q`, the velocity commanded last period `previous_velocity`, and the
    /// hand's reference poses at steps 1 … N (`references.size()` must be the horizon, else the
    /// result is not ok).
    const MpcResult& solve(const Joints& q, const Joints& previous_velocity,
                           std::span<const Pose> references) noexcept;

    const MpcSettings& settings() const noexcept { return settings_; }

private:
    struct Problem;
    MpcSettings settings_;
    Kinematics kinematics_;
    std::unique_ptr<Problem> problem_;
    MpcResult result_;
};

} // namespace duet::robot
