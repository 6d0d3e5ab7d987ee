#include "metrics/phase.hpp"
#include "take_builder.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace duet::metrics {
namespace {

using test::unit;

TEST(PhaseLocking, ConstantDifferenceIsOne) {
    // e^{i(φH − φR)} is the same unit vector every time: |mean| = 1.
    std::vector<double> human, partner;
    for (int n = 0; n < 1000; ++n) {
        human.push_back(0.01 * n);
        partner.push_back(0.01 * n - 0.7);
    }
    EXPECT_NEAR(phase_locking_value(human, partner).value(), 1.0, 1e-12);
}

TEST(PhaseLocking, IndependentPhasesAreNearZero) {
    // For N independent uniform phase differences |mean e^{iΔ}| is about sqrt(π / 4N); it
    // exceeds 4 / sqrt(N) with probability e^{−16}. Fixed seed, so the outcome is fixed too.
    constexpr int n = 10000;
    std::mt19937_64 rng(29);
    std::vector<double> human, partner;
    for (int i = 0; i < n; ++i) {
        human.push_back(2.0 * std::numbers::pi * unit(rng));
        partner.push_back(2.0 * std::numbers::pi * unit(rng));
    }
    const double si = phase_locking_value(human, partner).value();
    EXPECT_LT(si, 4.0 / std::sqrt(static_cast<double>(n)));
    EXPECT_GE(si, 0.0);
}

TEST(PhaseLocking, HalfTheTimeOppositeIsZero) {
    // Differences 0 and π alternate: the unit vectors cancel exactly.
    const std::vector<double> human = {0.0, std::numbers::pi, 0.0, std::numbers::pi};
    const std::vector<double> partner = {0.0, 0.0, 0.0, 0.0};
    EXPECT_NEAR(phase_locking_value(human, partner).value(), 0.0, 1e-15);
}

TEST(PhaseLocking, BadInput) {
    const std::vector<double> two = {0.0, 1.0}, one = {0.0};
    EXPECT_THROW(phase_locking_value(two, one), std::invalid_argument);
    EXPECT_EQ(phase_locking_value({}, {}).reason(), Reason::no_values);
    EXPECT_EQ(PhaseLockingSum().value().reason(), Reason::no_phase_samples);
}

TEST(PhaseLockingSum, RunInClosedFormEqualsSampleBySample) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 50; ++trial) {
        const double first = 20.0 * unit(rng) - 10.0;
        const double increment = trial % 5 == 0 ? 0.0 : 0.2 * unit(rng) - 0.1;
        const auto count = static_cast<std::size_t>(1 + rng() % 3000);
        PhaseLockingSum direct, run;
        for (std::size_t m = 0; m < count; ++m)
            direct.add(first + static_cast<double>(m) * increment);
        run.add_run(first, increment, count);
        ASSERT_EQ(run.count(), count);
        EXPECT_NEAR(run.value().value(), direct.value().value(), 1e-9) << trial;
    }
}

TEST(PhaseLockingSum, MergesAndIgnoresNonFinite) {
    PhaseLockingSum a, b;
    a.add(0.0);
    b.add(std::numbers::pi);
    b.add(std::nan(""));
    a.add(b);
    EXPECT_EQ(a.count(), 2u);
    EXPECT_NEAR(a.value().value(), 0.0, 1e-15);
}

TEST(WrapPhase, IntoMinusPiToPi) {
    EXPECT_NEAR(wrap_phase(3.0 * std::numbers::pi / 2.0), -std::numbers::pi / 2.0, 1e-15);
    EXPECT_NEAR(wrap_phase(-3.0 * std::numbers::pi / 2.0), std::numbers::pi / 2.0, 1e-15);
    EXPECT_NEAR(wrap_phase(0.1 + 20.0 * std::numbers::pi), 0.1, 1e-13);
    EXPECT_EQ(wrap_phase(-std::numbers::pi), std::numbers::pi);
    EXPECT_EQ(wrap_phase(std::numbers::pi), std::numbers::pi);
}

} // namespace
} // namespace duet::metrics
