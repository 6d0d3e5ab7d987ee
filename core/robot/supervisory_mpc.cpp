#include "robot/supervisory_mpc.hpp"

#include "robot/box_qp.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <libalglib/optimization.h>

namespace duet::robot {

namespace {

bool finite(const Joints& v) {
    return v.allFinite();
}

} // namespace

std::optional<std::string> MpcSettings::problem() const {
    if (horizon < 1 || horizon > 50)
        return "the horizon must be 1..50 steps";
    if (!(step >= 0.0005 && step <= 0.02))
        return "the step must be 0.5..20 ms";
    if (!(tracking_weight > 0.0 && std::isfinite(tracking_weight)) ||
        !(effort_weight > 0.0 && std::isfinite(effort_weight)))
        return "the weights must be positive and finite";
    if (!(acceleration_weight >= 0.0 && std::isfinite(acceleration_weight)))
        return "the acceleration weight must be finite and not negative";
    if (!(rotation_scale > 0.0 && std::isfinite(rotation_scale)))
        return "the rotation scale must be positive and finite";
    if (!finite(max_velocity) || !(max_velocity.array() > 0.0).all())
        return "the speed bounds must be positive and finite";
    if (max_acceleration.hasNaN() || !(max_acceleration.array() > 0.0).all())
        return "the acceleration bounds must be positive";
    if (!box_min.allFinite() || !box_max.allFinite() || !box_frame.matrix().allFinite())
        return "the workspace box must be finite";
    if (!(box_margin >= 0.0) || !((box_max - box_min).array() > 2.0 * box_margin).all())
        return "the workspace box is empty (less its margin)";
    return std::nullopt;
}

MpcSettings mpc_settings(const SafetyLimits& limits, int horizon, double margin) {
    MpcSettings s;
    s.horizon = horizon;
    s.step = limits.period;
    s.max_velocity = margin * limits.max_velocity;
    s.max_acceleration = margin * limits.max_acceleration;
    s.box_frame = limits.box_frame;
    s.box_min = limits.box_min;
    s.box_max = limits.box_max;
    return s;
}

struct SupervisoryMpc::Problem {
    int n = 0;
    Eigen::MatrixXd q;                              // the quadratic term (0.5 zᵀ Q z)
    Eigen::VectorXd b;                              // the linear term
    Eigen::VectorXd z;                              // the solution
    Eigen::VectorXd warm;                           // the last solution, shifted by a step
    Eigen::Matrix<double, 6, Eigen::Dynamic> delta; // x*_k − x_0, k = 1 … N
    std::vector<char> pinned;                       // (step, finger, axis) held at the box
    Eigen::VectorXd lower, upper, scale;            // the box constraints, the variables' scale
    Eigen::VectorXd qz;                             // Q z, for the cost
    BoxQp qp;
    explicit Problem(int size) : qp(size) {}
    // MpcSolver::QuickQp
    alglib::minqpstate state;
    alglib::minqpreport report;
    alglib::real_2d_array qa;
    alglib::real_1d_array ba, lo, hi, start, za, sa;
};

SupervisoryMpc::SupervisoryMpc(const RobotModel& model, const MpcSettings& settings)
    : settings_(settings), kinematics_(model) {
    if (const auto why = settings.problem())
        throw std::invalid_argument("robot::SupervisoryMpc: " + *why);
    const int n = kJointCount * settings.horizon;
    problem_ = std::make_unique<Problem>(n);
    Problem& p = *problem_;
    p.n = n;
    p.q.setZero(n, n);
    p.b.setZero(n);
    p.z.setZero(n);
    p.warm.setZero(n);
    p.delta.setZero(6, settings.horizon);
    p.pinned.assign(static_cast<std::size_t>(settings.horizon * kFingerCount * 3), 0);
    p.lower.setZero(n);
    p.upper.setZero(n);
    p.scale.setZero(n);
    p.qz.setZero(n);
    for (int i = 0; i < n; ++i)
        p.scale(i) = settings.max_velocity(i % kJointCount);
    if (settings.solver == MpcSolver::QuickQp) {
        p.qa.setlength(n, n);
        p.ba.setlength(n);
        p.lo.setlength(n);
        p.hi.setlength(n);
        p.start.setlength(n);
        p.za.setlength(n);
        p.sa.setlength(n);
        for (int i = 0; i < n; ++i)
            p.sa[i] = p.scale(i);
        alglib::minqpcreate(n, p.state);
        alglib::minqpsetscale(p.state, p.sa);
        alglib::minqpsetalgoquickqp(p.state, 1e-12, 0.0, 0.0, 100, true);
    }
    result_.velocity.setZero();
    result_.next.setZero();
}

SupervisoryMpc::~SupervisoryMpc() = default;
SupervisoryMpc::SupervisoryMpc(SupervisoryMpc&&) noexcept = default;
SupervisoryMpc& SupervisoryMpc::operator=(SupervisoryMpc&&) noexcept = default;

const MpcResult& SupervisoryMpc::solve(const Joints& q, const Joints& previous_velocity,
                                       std::span<const Pose> references) noexcept {
    const MpcSettings& s = settings_;
    Problem& p = *problem_;
    const int horizon = s.horizon;
    const int n = p.n;
    const double dt = s.step;
    MpcResult& r = result_;
    r = MpcResult{};
    r.velocity.setZero();
    r.next = q;
    if (static_cast<int>(references.size()) != horizon || !finite(q) || !finite(previous_velocity))
        return r;
    for (const Pose& ref : references)
        if (!ref.matrix().allFinite())
            return r;

    // The task and its Jacobian at q: middle fingertip position, scaled hand orientation.
    const Pose hand = kinematics_.hand(q);
    const Eigen::Vector3d tip =
        (hand * kinematics_.model().fingertip_offset(Finger::Middle)).translation();
    Eigen::Matrix<double, 6, kJointCount> a;
    a.topRows<3>() = kinematics_.fingertip_jacobian(q, Finger::Middle);
    a.bottomRows<3>() = s.rotation_scale * kinematics_.jacobian(q).bottomRows<3>();
    a *= dt;
    const Eigen::Matrix<double, kJointCount, kJointCount> g = a.transpose() * a;

    const Pose& middle = kinematics_.model().fingertip_offset(Finger::Middle);
    double constant = 0.0;
    for (int k = 0; k < horizon; ++k) {
        const Pose& ref = references[static_cast<std::size_t>(k)];
        p.delta.col(k).head<3>() = (ref * middle).translation() - tip;
        const Eigen::AngleAxisd turn(ref.linear() * hand.linear().transpose());
        p.delta.col(k).tail<3>() = s.rotation_scale * turn.angle() * turn.axis();
        constant += s.tracking_weight * p.delta.col(k).squaredNorm();
    }

    // Q block (i, j) = 2 w1 G (N − max(i, j)) + 2 w2 I δij; b_i = −2 w1 Aᵀ Σ_{k > i} δ_k.
    const double w1 = s.tracking_weight, w2 = s.effort_weight;
    for (int i = 0; i < horizon; ++i)
        for (int j = 0; j < horizon; ++j) {
            auto block = p.q.block<kJointCount, kJointCount>(i * kJointCount, j * kJointCount);
            block = (2.0 * w1 * static_cast<double>(horizon - std::max(i, j))) * g;
            if (i == j)
                block.diagonal().array() += 2.0 * w2;
        }
    // w3 Σ ‖(v_k − v_{k−1})/dt‖², v_{−1} = previous_velocity.
    const double c = s.acceleration_weight / (dt * dt);
    if (c > 0.0) {
        for (int k = 0; k < horizon; ++k) {
            p.q.block<kJointCount, kJointCount>(k * kJointCount, k * kJointCount)
                .diagonal()
                .array() += 2.0 * c;
            if (k > 0) {
                p.q.block<kJointCount, kJointCount>((k - 1) * kJointCount, (k - 1) * kJointCount)
                    .diagonal()
                    .array() += 2.0 * c;
                p.q.block<kJointCount, kJointCount>(k * kJointCount, (k - 1) * kJointCount)
                    .diagonal()
                    .array() -= 2.0 * c;
                p.q.block<kJointCount, kJointCount>((k - 1) * kJointCount, k * kJointCount)
                    .diagonal()
                    .array() -= 2.0 * c;
            }
        }
        constant += c * previous_velocity.squaredNorm();
    }
    Eigen::Matrix<double, 6, 1> tail = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = horizon - 1; i >= 0; --i) {
        tail += p.delta.col(i); // Σ_{k = i+1 … N} δ_k (column i is step i + 1)
        p.b.segment<kJointCount>(i * kJointCount) = -2.0 * w1 * a.transpose() * tail;
    }
    p.b.head<kJointCount>() -= 2.0 * c * previous_velocity;

    // Speed bounds; the first step also within the acceleration bound of the last velocity.
    for (int k = 0; k < horizon; ++k)
        for (int i = 0; i < kJointCount; ++i) {
            double lo = -s.max_velocity(i), hi = s.max_velocity(i);
            if (k == 0 && std::isfinite(s.max_acceleration(i))) {
                const double reach = s.max_acceleration(i) * dt;
                lo = std::max(lo, previous_velocity(i) - reach);
                hi = std::min(hi, previous_velocity(i) + reach);
                if (lo > hi)
                    lo = hi =
                        std::clamp(previous_velocity(i), -s.max_velocity(i), s.max_velocity(i));
            }
            const int v = k * kJointCount + i;
            p.lower(v) = lo;
            p.upper(v) = hi;
            p.z(v) = std::clamp(p.warm(v), lo, hi);
        }

    // The fingertips in the box frame, and their rows: y_{k,f} = y0_f + B_f Σ_{j<k} v_j.
    const Eigen::Matrix3d to_box = s.box_frame.linear().transpose();
    std::array<Eigen::Vector3d, kFingerCount> y0;
    std::array<Eigen::Matrix<double, 3, kJointCount>, kFingerCount> rows;
    for (const Finger f : kAllFingers) {
        const auto fi = static_cast<std::size_t>(index(f));
        y0[fi] =
            s.box_frame.inverse() * (hand * kinematics_.model().fingertip_offset(f)).translation();
        rows[fi] = dt * to_box * kinematics_.fingertip_jacobian(q, f);
    }
    const Eigen::Vector3d low = s.box_min.array() + s.box_margin;
    const Eigen::Vector3d high = s.box_max.array() - s.box_margin;
    std::fill(p.pinned.begin(), p.pinned.end(), 0);
    const double penalty = 1e4 * w1;

    try {
        for (int round = 0;; ++round) {
            // Each round starts from the last one's solution (the first from the warm start).
            if (s.solver == MpcSolver::ActiveSet) {
                if (p.qp.solve(p.q, p.b, p.lower, p.upper, p.scale, p.z) == BoxQp::Status::Failed)
                    return r;
            } else {
                for (int i = 0; i < n; ++i) {
                    p.ba[i] = p.b(i);
                    p.lo[i] = p.lower(i);
                    p.hi[i] = p.upper(i);
                    p.start[i] = p.z(i);
                    for (int j = 0; j < n; ++j)
                        p.qa[i][j] = p.q(i, j);
                }
                alglib::minqpsetquadraticterm(p.state, p.qa, true);
                alglib::minqpsetlinearterm(p.state, p.ba);
                alglib::minqpsetbc(p.state, p.lo, p.hi);
                alglib::minqpsetstartingpoint(p.state, p.start);
                alglib::minqpoptimize(p.state);
                alglib::minqpresultsbuf(p.state, p.za, p.report);
                if (p.report.terminationtype <= 0)
                    return r;
                for (int i = 0; i < n; ++i)
                    p.z(i) = p.za[i];
            }
            if (round == kMaxResolves)
                break;
            // Pin every predicted fingertip coordinate that left the box (less the margin).
            bool added = false;
            Joints sum = Joints::Zero();
            for (int k = 1; k <= horizon; ++k) {
                sum += p.z.segment<kJointCount>((k - 1) * kJointCount);
                for (int f = 0; f < kFingerCount; ++f) {
                    const Eigen::Vector3d y =
                        y0[static_cast<std::size_t>(f)] + rows[static_cast<std::size_t>(f)] * sum;
                    for (int axis = 0; axis < 3; ++axis) {
                        const auto id =
                            static_cast<std::size_t>(((k - 1) * kFingerCount + f) * 3 + axis);
                        if (p.pinned[id] || (y(axis) >= low(axis) && y(axis) <= high(axis)))
                            continue;
                        p.pinned[id] = 1;
                        added = true;
                        ++r.workspace_rows;
                        const double face = y(axis) < low(axis) ? low(axis) : high(axis);
                        const double target = face - y0[static_cast<std::size_t>(f)](axis);
                        const Eigen::Matrix<double, 1, kJointCount> row =
                            rows[static_cast<std::size_t>(f)].row(axis);
                        const Eigen::Matrix<double, kJointCount, kJointCount> outer =
                            2.0 * penalty * row.transpose() * row;
                        for (int i = 0; i < k; ++i) {
                            p.b.segment<kJointCount>(i * kJointCount) -=
                                2.0 * penalty * target * row.transpose();
                            for (int j = 0; j < k; ++j)
                                p.q.block<kJointCount, kJointCount>(i * kJointCount,
                                                                    j * kJointCount) += outer;
                        }
                        constant += penalty * target * target;
                    }
                }
            }
            if (!added)
                break;
            ++r.resolves;
        }
    } catch (...) {
        return r;
    }

    p.qz.noalias() = p.q * p.z;
    r.cost = 0.5 * p.z.dot(p.qz) + p.b.dot(p.z) + constant;
    // Warm start for the next cycle: the plan shifted by a step, its last step repeated.
    p.warm.head(n - kJointCount) = p.z.tail(n - kJointCount);
    p.warm.tail<kJointCount>() = p.z.tail<kJointCount>();

    // v_0, shortened until the fingertips at q + v_0 dt are inside the box by forward kinematics.
    const Joints v0 = p.z.head<kJointCount>();
    for (double scale = 1.0; scale > 0.03; scale *= 0.5) {
        const Joints next = q + scale * dt * v0;
        bool inside = true;
        for (const Eigen::Vector3d& f : kinematics_.fingertips(next)) {
            const Eigen::Vector3d y = s.box_frame.inverse() * f;
            inside = inside && (y.array() >= s.box_min.array()).all() &&
                     (y.array() <= s.box_max.array()).all();
        }
        if (inside) {
            r.ok = true;
            r.velocity = scale * v0;
            r.next = next;
            r.first_step_scale = scale;
            return r;
        }
    }
    r.ok = true;
    r.first_step_scale = 0.0;
    return r;
}

} // namespace duet::robot
