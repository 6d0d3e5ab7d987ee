#pragma once

#include <Eigen/Core>
#include <vector>

namespace duet::robot {

/// A dense, strictly convex QP with box constraints only,
///     minimise 0.5 zᵀ Q z + bᵀ z  subject to  lower <= z <= upper,
/// solved by a primal active-set method: each iteration fixes the working set's variables at
/// their bounds and takes the Newton step of the others (by a Cholesky factor of Q restricted to
/// them), stopping at the first bound in the way (which joins the working set); at the face's
/// minimum the bound with the most negative multiplier leaves the set, and when none has a
/// negative one the point is optimal. The factor is computed once a solve and then updated as
/// variables leave it (a row and column deleted: a rank-one update of the trailing block) or join
/// it (a row appended), O(n²) each rather than a new O(n³) factorisation. Every iterate is feasible
/// and the objective never rises, so the iteration cap returns the best point found (as a capped
/// QuickQP does). Q must be symmetric positive definite (the MPC's is: its effort weight is
/// positive).
///
/// The supervisory MPC's QP was solved with ALGLIB's QuickQP; this solver gives the same answers
/// (tests/core/robot/box_qp_test.cpp compares them) in a fraction of the time: its first Newton
/// step from a warm start is usually the answer, where QuickQP spends its iterations on gradient
/// projection and on copying and checking its input. Every buffer is allocated at construction:
/// solve() does not allocate.
class BoxQp {
public:
    enum class Status {
        Optimal,    ///< the KKT conditions hold (to rounding)
        Iterations, ///< the iteration cap stopped it at a feasible point
        Failed,     ///< a restricted Q was not positive definite, or the input not finite
    };

    explicit BoxQp(int n);

    /// Solves from `z` (in: the starting point, clamped into the box; out: the solution).
    /// `scale` (positive, the variables' typical magnitudes) sets the multipliers' tolerance.
    Status solve(const Eigen::MatrixXd& q, const Eigen::VectorXd& b, const Eigen::VectorXd& lower,
                 const Eigen::VectorXd& upper, const Eigen::VectorXd& scale,
                 Eigen::VectorXd& z) noexcept;

    int size() const noexcept { return n_; }
    /// Active-set iterations of the last solve (Newton steps and releases).
    int iterations() const noexcept { return iterations_; }
    /// Full Cholesky factorisations of the last solve (the rest of its steps update the factor).
    int factorisations() const noexcept { return factorisations_; }

private:
    enum Bound : signed char { Free = 0, AtLower = -1, AtUpper = 1, Fixed = 2 };

    bool factor_free(const Eigen::MatrixXd& q) noexcept;
    void remove_free(int position) noexcept;
    bool append_free(const Eigen::MatrixXd& q, int variable) noexcept;

    int n_;
    int iterations_ = 0;
    int factorisations_ = 0;
    std::vector<signed char> state_;
    std::vector<int> free_; // the free variables, in the factor's order
    int free_count_ = 0;
    Eigen::MatrixXd l_;   // L Lᵀ = Q restricted to free_ (lower triangle, top-left free_count_)
    Eigen::VectorXd g_;   // Q z + b
    Eigen::VectorXd rhs_; // the free variables' Newton step
    Eigen::VectorXd work_;
};

} // namespace duet::robot
