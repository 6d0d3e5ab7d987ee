// The MPC's own box-constrained QP solver (BoxQp) against the optimality (KKT) conditions and
// against ALGLIB's QuickQP, which solved the MPC before it: on random problems, on the MPC
// problems of supervisory_mpc_test.cpp (one step unconstrained, at a speed bound, at the
// acceleration bound, chasing a reference below the keys, tracking a moving one). The whole
// control cycle on either solver: control_cycle_equivalence_test.cpp.
#include "limiter_fixture.hpp"
#include "robot/box_qp.hpp"
#include "robot/supervisory_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <libalglib/optimization.h>

namespace duet::robot {
namespace box_qp_test {

using music::Chord;

/// A random QP shaped like the MPC's: Q = Mᵀ M + εI with M's columns of very different sizes
/// (condition number about 1e6), bounds around the unconstrained minimiser so that some bind.
struct RandomQp {
    Eigen::MatrixXd q;
    Eigen::VectorXd b, lower, upper, scale;
    RandomQp(int n, std::mt19937& rng) {
        std::normal_distribution<double> normal;
        std::uniform_real_distribution<double> uniform(0.2, 1.5);
        Eigen::MatrixXd m(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                m(i, j) = normal(rng) * std::pow(10.0, -3.0 * j / n);
        q = m.transpose() * m + 1e-6 * Eigen::MatrixXd::Identity(n, n);
        b.resize(n);
        lower.resize(n);
        upper.resize(n);
        scale.resize(n);
        for (int i = 0; i < n; ++i) {
            b(i) = normal(rng);
            scale(i) = uniform(rng);
        }
        const Eigen::VectorXd free = q.ldlt().solve(-b);
        for (int i = 0; i < n; ++i) {
            // Half the variables' bounds inside the unconstrained minimiser's reach.
            const double reach = (i % 2 == 0 ? 0.3 : 3.0) * std::abs(free(i)) + 0.01;
            lower(i) = -reach * uniform(rng);
            upper(i) = reach * uniform(rng);
        }
    }
    double objective(const Eigen::VectorXd& z) const { return 0.5 * z.dot(q * z) + b.dot(z); }
};

/// The largest violation of the box-constrained KKT conditions, in units of the largest scaled
/// gradient term: a free variable's gradient, an upper bound's positive gradient, a lower bound's
/// negative one.
double kkt_violation(const Eigen::MatrixXd& q, const Eigen::VectorXd& b,
                     const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                     const Eigen::VectorXd& scale, const Eigen::VectorXd& z) {
    const Eigen::VectorXd g = q * z + b;
    const double unit = std::max((scale.array() * b.array()).abs().maxCoeff(),
                                 (scale.array() * (q * z).array()).abs().maxCoeff());
    double worst = 0.0;
    for (int i = 0; i < z.size(); ++i) {
        if (z(i) < lower(i) || z(i) > upper(i))
            return std::numeric_limits<double>::infinity();
        const double gi = g(i) * scale(i);
        const double width = upper(i) - lower(i);
        if (z(i) <= lower(i) + 1e-12 * width)
            worst = std::max(worst, -gi);
        else if (z(i) >= upper(i) - 1e-12 * width)
            worst = std::max(worst, gi);
        else
            worst = std::max(worst, std::abs(gi));
    }
    return worst / unit;
}

/// ALGLIB's QuickQP with the MPC's settings (tolerance 1e-12, 100 outer iterations, Newton phase).
Eigen::VectorXd quick_qp(const RandomQp& p, const Eigen::VectorXd& start) {
    const int n = static_cast<int>(p.b.size());
    alglib::real_2d_array a;
    alglib::real_1d_array b, lo, hi, s, x0, x;
    a.setlength(n, n);
    b.setlength(n);
    lo.setlength(n);
    hi.setlength(n);
    s.setlength(n);
    x0.setlength(n);
    for (int i = 0; i < n; ++i) {
        b[i] = p.b(i);
        lo[i] = p.lower(i);
        hi[i] = p.upper(i);
        s[i] = p.scale(i);
        x0[i] = std::clamp(start(i), p.lower(i), p.upper(i));
        for (int j = 0; j < n; ++j)
            a[i][j] = p.q(i, j);
    }
    alglib::minqpstate state;
    alglib::minqpreport report;
    alglib::minqpcreate(n, state);
    alglib::minqpsetscale(state, s);
    alglib::minqpsetalgoquickqp(state, 1e-12, 0.0, 0.0, 100, true);
    alglib::minqpsetquadraticterm(state, a, true);
    alglib::minqpsetlinearterm(state, b);
    alglib::minqpsetbc(state, lo, hi);
    alglib::minqpsetstartingpoint(state, x0);
    alglib::minqpoptimize(state);
    alglib::minqpresults(state, x, report);
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i)
        z(i) = x[i];
    return z;
}

TEST(BoxQp, RandomProblemsMeetTheKktConditionsAndMatchQuickQp) {
    std::mt19937 rng(20261221);
    int bound_total = 0, steps = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int n = trial % 2 == 0 ? 60 : 12;
        const RandomQp p(n, rng);
        BoxQp qp(n);
        Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
        const BoxQp::Status status = qp.solve(p.q, p.b, p.lower, p.upper, p.scale, z);
        ASSERT_EQ(status, BoxQp::Status::Optimal) << "trial " << trial;
        steps += qp.iterations();
        EXPECT_LT(kkt_violation(p.q, p.b, p.lower, p.upper, p.scale, z), 1e-9) << "trial " << trial;
        for (int i = 0; i < n; ++i)
            bound_total += z(i) == p.lower(i) || z(i) == p.upper(i);
        // The same minimiser as QuickQP's (strictly convex: it is unique), to within 1e-6 of
        // each variable's box width (QuickQP stops at its tolerance, and along Q's weakest
        // directions a tiny difference in the objective is a larger one in z; 2.4e-7 seen),
        // and an objective no higher.
        const Eigen::VectorXd reference = quick_qp(p, Eigen::VectorXd::Zero(n));
        const Eigen::VectorXd width = p.upper - p.lower;
        EXPECT_LT(((z - reference).array() / width.array()).abs().maxCoeff(), 1e-6)
            << "trial " << trial;
        EXPECT_LE(p.objective(z), p.objective(reference) + 1e-12 * std::abs(p.objective(z)))
            << "trial " << trial;
        // A warm start at the answer is the answer, found without a further step.
        Eigen::VectorXd again = z;
        ASSERT_EQ(qp.solve(p.q, p.b, p.lower, p.upper, p.scale, again), BoxQp::Status::Optimal);
        EXPECT_LT(((again - z).array() / width.array()).abs().maxCoeff(), 1e-12);
        EXPECT_EQ(qp.factorisations(), 1);
    }
    EXPECT_GT(bound_total, 100); // the bounds mattered
    EXPECT_GT(steps, 40 * 10);   // and the factor's updates (a step each) were exercised
}

TEST(BoxQp, FixedVariablesStayAtTheirValueAndBadInputFails) {
    std::mt19937 rng(7);
    RandomQp p(12, rng);
    p.lower(3) = p.upper(3) = 0.25;
    BoxQp qp(12);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(12);
    ASSERT_EQ(qp.solve(p.q, p.b, p.lower, p.upper, p.scale, z), BoxQp::Status::Optimal);
    EXPECT_EQ(z(3), 0.25);
    Eigen::VectorXd nan = z;
    nan(0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(qp.solve(p.q, p.b, p.lower, p.upper, p.scale, nan), BoxQp::Status::Failed);
    Eigen::MatrixXd indefinite = p.q;
    indefinite(5, 5) = -1.0;
    z.setZero();
    EXPECT_EQ(qp.solve(indefinite, p.b, p.lower, p.upper, p.scale, z), BoxQp::Status::Failed);
}

/// Two MPCs with the same settings, one on each solver, fed the same inputs.
class MpcSolversTest : public ::testing::Test {
protected:
    test::LimiterWorld world;

    /// The largest difference of v_0 between the solvers, in units of the speed bounds, over
    /// the cases run; their workspace rows and first-step scales must be equal.
    double worst_velocity = 0.0;
    double worst_cost = 0.0; // relative, with a floor of 1e-12 (a micrometre squared)

    MpcSettings settings(int horizon) const { return mpc_settings(world.limits, horizon); }

    const MpcResult& both(SupervisoryMpc& active_set, SupervisoryMpc& quick_qp, const Joints& q,
                          const Joints& v, const std::vector<Pose>& refs) {
        const MpcResult& reference = quick_qp.solve(q, v, refs);
        const MpcResult& mine = active_set.solve(q, v, refs);
        EXPECT_EQ(mine.ok, reference.ok);
        EXPECT_EQ(mine.workspace_rows, reference.workspace_rows);
        EXPECT_EQ(mine.first_step_scale, reference.first_step_scale);
        const Joints bound = active_set.settings().max_velocity;
        worst_velocity = std::max(
            worst_velocity,
            ((mine.velocity - reference.velocity).array() / bound.array()).abs().maxCoeff());
        worst_cost = std::max(worst_cost, std::abs(mine.cost - reference.cost) /
                                              (std::abs(reference.cost) + 1e-12));
        return reference;
    }
    std::pair<SupervisoryMpc, SupervisoryMpc> pair(MpcSettings s) const {
        s.solver = MpcSolver::ActiveSet;
        SupervisoryMpc a(world.model, s);
        s.solver = MpcSolver::QuickQp;
        SupervisoryMpc b(world.model, s);
        return {std::move(a), std::move(b)};
    }
};

// The tolerance: v_0 within 1e-6 of the speed bound (0.95 rad/s: 1e-6 rad/s, 8e-9 rad in a 125 Hz
// step; 2.4e-8 of the bound seen) and the cost within 1e-6 relative (plus 1e-12, a square
// micrometre, when the hand is on its reference and the cost nearly zero). QuickQP stops at its
// own tolerance; BoxQp's answer meets the KKT conditions to rounding.
constexpr double kVelocityTolerance = 1e-6;
constexpr double kCostTolerance = 1e-6;

TEST_F(MpcSolversTest, OneStepCasesAgree) {
    const Joints q = world.start;
    const Eigen::Matrix3d kb = world.keyboard.frame().linear();
    for (const double along : {0.002, 0.05}) { // inside the speed bounds, then far beyond them
        for (const bool from_rest : {true, false}) {
            MpcSettings s = settings(1);
            s.effort_weight = 1e-6;
            s.max_acceleration.setConstant(std::numeric_limits<double>::infinity());
            auto [a, b] = pair(s);
            Pose ref = world.kinematics.hand(q);
            ref.translation() += kb * Eigen::Vector3d(along, 0.0, 0.001);
            ref.linear() = Eigen::AngleAxisd(0.002, kb.col(2)).toRotationMatrix() * ref.linear();
            const Joints u = from_rest ? Joints::Zero() : Joints::Constant(0.01);
            EXPECT_TRUE(both(a, b, q, u, std::vector<Pose>(1, ref)).ok);
        }
    }
    // Horizon 5 from 0.1 rad/s everywhere, pulled 5 cm: at the first step's acceleration bound.
    auto [a, b] = pair(settings(5));
    Pose ref = world.kinematics.hand(q);
    ref.translation() += kb * Eigen::Vector3d(0.05, 0.0, 0.0);
    EXPECT_TRUE(both(a, b, q, Joints::Constant(0.1), std::vector<Pose>(5, ref)).ok);
    std::cout << "one step: worst v0 difference " << worst_velocity << " of the bound, cost "
              << worst_cost << " relative\n";
    EXPECT_LT(worst_velocity, kVelocityTolerance);
    EXPECT_LT(worst_cost, kCostTolerance);
}

TEST_F(MpcSolversTest, ChasingAReferenceBelowTheKeysAgrees) {
    const MpcSettings s = settings(10);
    auto [a, b] = pair(s);
    Joints q = world.start;
    Joints v = Joints::Zero();
    Pose ref = world.kinematics.hand(q);
    const Eigen::Matrix3d kb = world.keyboard.frame().linear();
    ref.translation() +=
        kb * Eigen::Vector3d(0.0, world.keyboard.geometry().key_depth / 2 + 0.02,
                             -0.03 - 0.05 - world.keyboard.geometry().key_top_height);
    const std::vector<Pose> refs(static_cast<std::size_t>(s.horizon), ref);
    int pinned = 0;
    for (int k = 0; k < 500; ++k) {
        const MpcResult& r = both(a, b, q, v, refs);
        ASSERT_TRUE(r.ok) << "cycle " << k;
        pinned += r.workspace_rows > 0;
        v = r.velocity;
        q = r.next;
    }
    EXPECT_GT(pinned, 0); // the workspace rows were exercised
    std::cout << "below the keys: worst v0 difference " << worst_velocity << " of the bound, cost "
              << worst_cost << " relative\n";
    EXPECT_LT(worst_velocity, kVelocityTolerance);
    EXPECT_LT(worst_cost, kCostTolerance);
}

TEST_F(MpcSolversTest, TrackingAMovingReferenceAgrees) {
    const MpcSettings s = settings(10);
    auto [a, b] = pair(s);
    Joints q = world.lifted(0.015);
    Joints v = Joints::Zero();
    const Pose from = world.keyboard.chord_hand_pose(Chord::C, 0.015);
    const Pose to = world.keyboard.chord_hand_pose(Chord::F, 0.015);
    auto reference = [&](double t) {
        const double tau = std::clamp(t / 0.6, 0.0, 1.0);
        const double sigma = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
        Pose p = from;
        p.translation() += sigma * (to.translation() - from.translation());
        return p;
    };
    std::vector<Pose> refs(static_cast<std::size_t>(s.horizon));
    for (int k = 0; k < 125; ++k) {
        for (int j = 0; j < s.horizon; ++j)
            refs[static_cast<std::size_t>(j)] = reference((k + j + 1) * s.step);
        const MpcResult& r = both(a, b, q, v, refs);
        ASSERT_TRUE(r.ok);
        v = r.velocity;
        q = r.next;
    }
    std::cout << "tracking: worst v0 difference " << worst_velocity << " of the bound, cost "
              << worst_cost << " relative\n";
    EXPECT_LT(worst_velocity, kVelocityTolerance);
    EXPECT_LT(worst_cost, kCostTolerance);
}

} // namespace box_qp_test
} // namespace duet::robot
