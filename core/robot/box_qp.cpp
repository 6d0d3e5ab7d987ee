#include "robot/box_qp.hpp"

#include <algorithm>
#include <cmath>

namespace duet::robot {

BoxQp::BoxQp(int n)
    : n_(n), state_(static_cast<std::size_t>(n), Free), free_(static_cast<std::size_t>(n), 0),
      l_(n, n), g_(n), rhs_(n), work_(n) {
    l_.setZero();
    g_.setZero();
    rhs_.setZero();
    work_.setZero();
}

bool BoxQp::factor_free(const Eigen::MatrixXd& q) noexcept {
    free_count_ = 0;
    for (int i = 0; i < n_; ++i)
        if (state_[static_cast<std::size_t>(i)] == Free)
            free_[static_cast<std::size_t>(free_count_++)] = i;
    const int m = free_count_;
    for (int c = 0; c < m; ++c) {
        const int qc = free_[static_cast<std::size_t>(c)];
        for (int r = c; r < m; ++r)
            l_(r, c) = q(free_[static_cast<std::size_t>(r)], qc);
    }
    ++factorisations_;
    // Right-looking Cholesky, a column at a time (faster than Eigen's blocked LLT at this size).
    for (int j = 0; j < m; ++j) {
        const double d = l_(j, j) - l_.row(j).head(j).squaredNorm();
        if (!(d > 0.0))
            return false;
        l_(j, j) = std::sqrt(d);
        const int below = m - j - 1;
        if (below > 0) {
            l_.col(j).segment(j + 1, below).noalias() -=
                l_.block(j + 1, 0, below, j) * l_.row(j).head(j).transpose();
            l_.col(j).segment(j + 1, below) /= l_(j, j);
        }
    }
    return true;
}

void BoxQp::remove_free(int k) noexcept {
    // Without row and column k, L's rows below k lose their k-th entry: [L31 l32 L33] becomes
    // [L31 L33], and L33 L33ᵀ + l32 l32ᵀ is the trailing block's product, a rank-one update.
    const int m = free_count_;
    const int t = m - k - 1;
    auto x = work_.head(t);
    x = l_.col(k).segment(k + 1, t);
    for (int r = k; r < m - 1; ++r) {
        for (int c = 0; c < k; ++c)
            l_(r, c) = l_(r + 1, c);
        for (int c = k; c <= r; ++c)
            l_(r, c) = l_(r + 1, c + 1);
    }
    for (int j = 0; j < t; ++j) {
        const int jj = k + j;
        const double ljj = l_(jj, jj);
        const double r = std::hypot(ljj, x(j));
        const double c = r / ljj, s = x(j) / ljj;
        l_(jj, jj) = r;
        for (int i = j + 1; i < t; ++i) {
            const int ii = k + i;
            l_(ii, jj) = (l_(ii, jj) + s * x(i)) / c;
            x(i) = c * x(i) - s * l_(ii, jj);
        }
    }
    for (int p = k; p < m - 1; ++p)
        free_[static_cast<std::size_t>(p)] = free_[static_cast<std::size_t>(p + 1)];
    free_count_ = m - 1;
}

bool BoxQp::append_free(const Eigen::MatrixXd& q, int i) noexcept {
    // The new last row [wᵀ d] of L: L w = Q(free, i), d² = Q(i, i) − wᵀw.
    const int m = free_count_;
    auto w = work_.head(m);
    for (int a = 0; a < m; ++a)
        w(a) = q(free_[static_cast<std::size_t>(a)], i);
    l_.topLeftCorner(m, m).triangularView<Eigen::Lower>().solveInPlace(w);
    const double d = q(i, i) - w.squaredNorm();
    // Cancellation left too little of Q(i, i) to trust: the caller factorises afresh.
    if (!(d > 1e-10 * q(i, i)))
        return false;
    l_.row(m).head(m) = w.transpose();
    l_(m, m) = std::sqrt(d);
    free_[static_cast<std::size_t>(m)] = i;
    free_count_ = m + 1;
    return true;
}

BoxQp::Status BoxQp::solve(const Eigen::MatrixXd& q, const Eigen::VectorXd& b,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const Eigen::VectorXd& scale, Eigen::VectorXd& z) noexcept {
    iterations_ = 0;
    factorisations_ = 0;
    if (!q.allFinite() || !b.allFinite() || !lower.allFinite() || !upper.allFinite() ||
        !z.allFinite())
        return Status::Failed;
    for (int i = 0; i < n_; ++i) {
        auto& s = state_[static_cast<std::size_t>(i)];
        if (!(lower(i) < upper(i))) {
            s = Fixed;
            z(i) = upper(i);
        } else if (z(i) <= lower(i)) {
            s = AtLower;
            z(i) = lower(i);
        } else if (z(i) >= upper(i)) {
            s = AtUpper;
            z(i) = upper(i);
        } else {
            s = Free;
        }
    }
    if (!factor_free(q))
        return Status::Failed;
    bool at_minimum = false; // z minimises the objective on the working set's face
    const int cap = 4 * n_ + 20;
    for (; iterations_ < cap; ++iterations_) {
        g_.noalias() = q * z;
        g_ += b;
        const int m = free_count_;
        if (!at_minimum && m > 0) {
            // Newton step on the face: Q_FF p_F = −g_F.
            auto p = rhs_.head(m);
            for (int a = 0; a < m; ++a)
                p(a) = -g_(free_[static_cast<std::size_t>(a)]);
            const auto factor = l_.topLeftCorner(m, m);
            factor.triangularView<Eigen::Lower>().solveInPlace(p);
            factor.transpose().triangularView<Eigen::Upper>().solveInPlace(p);
            // As far along it as the box allows.
            double alpha = 1.0;
            int blocking = -1;
            signed char side = Free;
            for (int a = 0; a < m; ++a) {
                const int i = free_[static_cast<std::size_t>(a)];
                if (p(a) < 0.0 && z(i) + p(a) < lower(i)) {
                    const double t = (lower(i) - z(i)) / p(a);
                    if (t < alpha) {
                        alpha = t;
                        blocking = a;
                        side = AtLower;
                    }
                } else if (p(a) > 0.0 && z(i) + p(a) > upper(i)) {
                    const double t = (upper(i) - z(i)) / p(a);
                    if (t < alpha) {
                        alpha = t;
                        blocking = a;
                        side = AtUpper;
                    }
                }
            }
            alpha = std::max(alpha, 0.0);
            for (int a = 0; a < m; ++a) {
                const int i = free_[static_cast<std::size_t>(a)];
                z(i) = std::clamp(z(i) + alpha * p(a), lower(i), upper(i));
            }
            if (blocking < 0) {
                at_minimum = true;
                continue;
            }
            const int i = free_[static_cast<std::size_t>(blocking)];
            z(i) = side == AtLower ? lower(i) : upper(i);
            state_[static_cast<std::size_t>(i)] = side;
            remove_free(blocking);
            continue;
        }
        at_minimum = true;
        // At the face's minimum: release the bound whose multiplier is most negative, if any.
        double gradient_scale = 0.0;
        for (int i = 0; i < n_; ++i)
            gradient_scale = std::max(
                {gradient_scale, std::abs(scale(i) * b(i)), std::abs(scale(i) * (g_(i) - b(i)))});
        double worst = -1e-10 * gradient_scale;
        int release = -1;
        for (int i = 0; i < n_; ++i) {
            const signed char s = state_[static_cast<std::size_t>(i)];
            if (s != AtLower && s != AtUpper)
                continue;
            const double multiplier = (s == AtLower ? g_(i) : -g_(i)) * scale(i);
            if (multiplier < worst) {
                worst = multiplier;
                release = i;
            }
        }
        if (release < 0)
            return z.allFinite() ? Status::Optimal : Status::Failed;
        state_[static_cast<std::size_t>(release)] = Free;
        at_minimum = false;
        if (!append_free(q, release) && !factor_free(q))
            return Status::Failed;
    }
    return z.allFinite() ? Status::Iterations : Status::Failed;
}

} // namespace duet::robot
