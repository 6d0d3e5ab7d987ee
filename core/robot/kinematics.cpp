#include "robot/kinematics.hpp"

#include "robot/kdl_pose.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <limits>

namespace duet::robot {
namespace {

KDL::Frame to_frame(const Pose& p) noexcept {
    const Eigen::Matrix3d& r = p.linear();
    const Eigen::Vector3d& t = p.translation();
    return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                    r(2, 1), r(2, 2)),
                      KDL::Vector(t(0), t(1), t(2)));
}

/// Position weights 1 per metre, rotation 0.1 per radian: a 0.1 rad error counts like 1 cm,
/// about the hand's size.
Eigen::Matrix<double, 6, 1> ik_weights() {
    Eigen::Matrix<double, 6, 1> l;
    l << 1.0, 1.0, 1.0, 0.1, 0.1, 0.1;
    return l;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) noexcept {
    const double c = ((a.transpose() * b).trace() - 1.0) / 2.0;
    return std::acos(std::clamp(c, -1.0, 1.0));
}

} // namespace

struct Kinematics::Solvers {
    Solvers(const KDL::Chain& shared, const IkOptions& o)
        : chain(shared), fk(chain), jac(chain),
          ik(chain, ik_weights(), 1e-14, o.max_iterations, 1e-15), q(kJointCount),
          q_out(kJointCount), jacobian(kJointCount) {}
    /// A copy of its own: KDL::Joint caches its last pose in mutable members, so two threads must
    /// not evaluate the same chain. KDL's solvers keep references to it.
    KDL::Chain chain;
    KDL::ChainFkSolverPos_recursive fk;
    KDL::ChainJntToJacSolver jac;
    KDL::ChainIkSolverPos_LMA ik;
    KDL::JntArray q;
    KDL::JntArray q_out;
    KDL::Jacobian jacobian;
    KDL::Frame frame;

    void load(const Joints& joints) noexcept {
        for (int i = 0; i < kJointCount; ++i)
            q(static_cast<unsigned>(i)) = joints(i);
    }
};

Kinematics::Kinematics(const RobotModel& model) : Kinematics(model, IkOptions{}) {}

Kinematics::Kinematics(const RobotModel& model, const IkOptions& ik)
    : model_(model), options_(ik), solvers_(std::make_unique<Solvers>(model_.chain(), ik)) {
    for (const KDL::Segment& segment : solvers_->chain.segments)
        reach_ += segment.getFrameToTip().p.Norm();
    double finger = 0.0;
    for (Finger f : kAllFingers)
        finger = std::max(finger, model_.fingertip_offset(f).translation().norm());
    reach_ += finger;
}

std::vector<Eigen::Vector3d> Kinematics::segment_points(const Joints& q) const {
    std::vector<Eigen::Vector3d> points;
    points.reserve(solvers_->chain.getNrOfSegments() + 1);
    points.push_back(Eigen::Vector3d::Zero());
    // Segment by segment on a copy of the chain's segments' poses: KDL joints cache their last
    // pose, so the solvers' chain is not walked from a const method.
    KDL::Frame frame = KDL::Frame::Identity();
    int joint = 0;
    for (const KDL::Segment& segment : solvers_->chain.segments) {
        double angle = 0.0;
        if (segment.getJoint().getType() != KDL::Joint::None && joint < kJointCount)
            angle = q(joint++);
        frame = frame * KDL::Segment(segment).pose(angle);
        points.emplace_back(frame.p.x(), frame.p.y(), frame.p.z());
    }
    return points;
}

Kinematics::~Kinematics() = default;
Kinematics::Kinematics(Kinematics&&) noexcept = default;
Kinematics& Kinematics::operator=(Kinematics&&) noexcept = default;

Pose Kinematics::hand(const Joints& q) noexcept {
    solvers_->load(q);
    solvers_->fk.JntToCart(solvers_->q, solvers_->frame);
    return to_pose(solvers_->frame);
}

Pose Kinematics::fingertip(const Joints& q, Finger f) noexcept {
    return hand(q) * model_.fingertip_offset(f);
}

Fingertips Kinematics::fingertips(const Joints& q) noexcept {
    const Pose h = hand(q);
    Fingertips tips;
    for (Finger f : kAllFingers)
        tips[static_cast<std::size_t>(index(f))] = h * model_.fingertip_offset(f).translation();
    return tips;
}

Jacobian Kinematics::jacobian(const Joints& q) noexcept {
    solvers_->load(q);
    solvers_->jac.JntToJac(solvers_->q, solvers_->jacobian);
    return solvers_->jacobian.data;
}

Eigen::Matrix<double, 3, kJointCount> Kinematics::fingertip_jacobian(const Joints& q,
                                                                     Finger f) noexcept {
    const Jacobian j = jacobian(q);
    const Pose h = hand(q);
    // v_tip = v_hand + ω × r, r = hand → fingertip in base axes: v_tip = Jv − [r]× Jω.
    const Eigen::Vector3d r = h.linear() * model_.fingertip_offset(f).translation();
    Eigen::Matrix3d r_cross;
    r_cross << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
    return j.topRows<3>() - r_cross * j.bottomRows<3>();
}

bool Kinematics::newton(const Pose& target, Joints& q, int& iterations) noexcept {
    // Weighted as LMA weighs: e = L [p* − p; rotation vector of R* Rᵀ], J_L = L J (the geometric
    // Jacobian: the hand origin's velocity and the angular velocity, base axes), and each step
    // solves J_L dq = e (least squares with a negligible damping, for rank deficiency).
    const Eigen::Matrix<double, 6, 1> weights = ik_weights();
    double last = std::numeric_limits<double>::infinity();
    for (iterations = 0; iterations <= options_.newton_iterations; ++iterations) {
        const Pose h = hand(q);
        Eigen::Matrix<double, 6, 1> e;
        e.head<3>() = target.translation() - h.translation();
        const Eigen::AngleAxisd turn(target.linear() * h.linear().transpose());
        e.tail<3>() = turn.angle() * turn.axis();
        if (e.head<3>().norm() <= 1e-10 && e.tail<3>().norm() <= 1e-10)
            return true;
        e.array() *= weights.array();
        const double norm = e.norm();
        if (!(norm <= 0.5 * last) || iterations == options_.newton_iterations)
            return false; // not converging fast: LMA's job
        last = norm;
        const Jacobian j = weights.asDiagonal() * jacobian(q);
        Eigen::Matrix<double, 6, 6> normal = j.transpose() * j;
        normal.diagonal().array() += 1e-14;
        const Joints step = normal.ldlt().solve(j.transpose() * e);
        if (!step.allFinite() || step.cwiseAbs().maxCoeff() > 0.5)
            return false;
        q += step;
    }
    return false;
}

void Kinematics::classify(const Pose& target, IkResult& result) noexcept {
    const Pose reached = hand(result.q);
    result.position_error = (reached.translation() - target.translation()).norm();
    result.rotation_error = rotation_angle(reached.linear(), target.linear());
    if (!result.q.allFinite() || !(result.position_error <= options_.position_tolerance) ||
        !(result.rotation_error <= options_.rotation_tolerance)) {
        result.status = IkStatus::NotConverged;
        return;
    }
    const JointLimits& l = model_.limits();
    if ((result.q.array() < l.lower.array()).any() || (result.q.array() > l.upper.array()).any()) {
        result.status = IkStatus::OutsideLimits;
        return;
    }
    result.status = IkStatus::Converged;
}

IkResult Kinematics::inverse(const Pose& target, const Joints& seed) noexcept {
    IkResult result;
    result.q = seed;
    if (!target.matrix().allFinite() || !seed.allFinite()) {
        result.status = IkStatus::NotFinite;
        return result;
    }
    if (options_.newton_iterations > 0) {
        Joints q = seed;
        int iterations = 0;
        if (newton(target, q, iterations)) {
            result.q = q;
            result.iterations = iterations;
            classify(target, result);
            if (result.ok())
                return result;
            result.q = seed;
        }
    }
    solvers_->load(seed);
    solvers_->ik.CartToJnt(solvers_->q, to_frame(target), solvers_->q_out);
    result.iterations = solvers_->ik.lastNrOfIter;
    for (int i = 0; i < kJointCount; ++i)
        result.q(i) = solvers_->q_out(static_cast<unsigned>(i));
    classify(target, result);
    return result;
}

} // namespace duet::robot
