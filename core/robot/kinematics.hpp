#pragma once

#include "robot/joints.hpp"
#include "robot/robot_model.hpp"

#include <memory>
#include <vector>

namespace duet::robot {

enum class IkStatus : std::uint8_t {
    Converged,     ///< the solution reaches the target within the tolerances
    NotConverged,  ///< the solver stopped short of the target (unreachable, singular, iterations)
    OutsideLimits, ///< it reached the target with a joint outside the model's position limits
    NotFinite,     ///< the target or the seed held a NaN or an infinity
};

struct IkResult {
    IkStatus status = IkStatus::NotConverged;
    Joints q = Joints::Zero();   ///< the solver's last iterate (the seed when NotFinite)
    double position_error = 0.0; ///< m, |p(q) − p_target|
    double rotation_error = 0.0; ///< rad, angle of R(q)ᵀ R_target
    int iterations = 0;
    bool ok() const { return status == IkStatus::Converged; }
};

/// Forward kinematics, Jacobian and inverse kinematics of a RobotModel's chain (orocos-kdl). Holds
/// the solvers and their work buffers; every call is noexcept. Forward kinematics and the
/// Jacobians do not allocate; inverse() does: KDL's LMA solver makes about 36 small heap
/// allocations per call (measured; docs/robot-motion.md), so it belongs on the robot's control
/// thread, not in an audio callback. Not thread-safe: one instance per thread.
class Kinematics {
public:
    struct IkOptions {
        double position_tolerance = 1e-6; ///< m
        double rotation_tolerance = 1e-6; ///< rad
        int max_iterations = 500;
        /// Try Gauss–Newton steps from the seed first (at most `newton_iterations`, each at least
        /// halving the weighted error, to 1e-10 m and rad): for a target near the seed, as the
        /// control cycle's is, that is the solution KDL's LMA finds (to 1e-9 rad), in a twentieth
        /// of its time. Whenever they do not reach a converged solution inside the joint limits,
        /// LMA solves from the seed as without them, so the other outcomes are LMA's. 0: LMA only.
        int newton_iterations = 0;
    };

    explicit Kinematics(const RobotModel& model);
    Kinematics(const RobotModel& model, const IkOptions& ik);
    ~Kinematics();
    Kinematics(Kinematics&&) noexcept;
    Kinematics& operator=(Kinematics&&) noexcept;
    Kinematics(const Kinematics&) = delete;
    Kinematics& operator=(const Kinematics&) = delete;

    const RobotModel& model() const noexcept { return model_; }

    /// The hand's (the chain tip's) pose in the base frame.
    Pose hand(const Joints& q) noexcept;
    Pose fingertip(const Joints& q, Finger f) noexcept;
    Fingertips fingertips(const Joints& q) noexcept;
    /// Base-frame positions along the chain, for drawing: the base origin, then the tip of
    /// every segment in order (the next joint's origin; the last is the hand). Allocates.
    std::vector<Eigen::Vector3d> segment_points(const Joints& q) const;
    /// The chain stretched straight: the sum of its segments' lengths and the farthest
    /// fingertip's offset. No point of any pose is farther than that from the base.
    double reach() const noexcept { return reach_; }
    /// The hand's geometric Jacobian: twist (v at the hand origin, ω), base-frame axes.
    Jacobian jacobian(const Joints& q) noexcept;
    /// d(fingertip position)/dq, base-frame axes.
    Eigen::Matrix<double, 3, kJointCount> fingertip_jacobian(const Joints& q, Finger f) noexcept;
    /// Joints that put the hand at `target`, by KDL's Levenberg–Marquardt solver started at
    /// `seed` (the current pose, so the solution stays on the seed's branch).
    IkResult inverse(const Pose& target, const Joints& seed) noexcept;

private:
    struct Solvers;
    bool newton(const Pose& target, Joints& q, int& iterations) noexcept;
    void classify(const Pose& target, IkResult& result) noexcept;
    RobotModel model_;
    IkOptions options_;
    std::unique_ptr<Solvers> solvers_;
    double reach_ = 0.0;
};

} // namespace duet::robot
