#include "metrics/transfer_entropy.hpp"
#include "take_builder.hpp"

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace duet::metrics {
namespace {

using test::unit;

using Series = std::vector<std::optional<double>>;

Series series(std::initializer_list<double> values) {
    return Series(values.begin(), values.end());
}

TransferEntropyOptions binary() {
    TransferEntropyOptions o;
    o.bins = 2;
    o.surrogates = 0;
    return o;
}

// x = 0 1 1 0 1 0 0 1 and y_{t+1} = x_t (y_0 = 0): y = 0 0 1 1 0 1 0 0. k = l = 1, two bins
// (0 -> bin 0, 1 -> bin 1), seven transitions t = 0..6.
const Series kX = series({0, 1, 1, 0, 1, 0, 0, 1});
const Series kY = series({0, 0, 1, 1, 0, 1, 0, 0});

TEST(TransferEntropy, HandComputedDrivenDirection) {
    // X → Y: y_{t+1} is x_t, so p(y+ | y, x) = 1 and T = H(Y+ | Y).
    // y_t = 0 at t = 0, 1, 4, 6: next y is 0, 1, 1, 0 -> 1 bit; y_t = 1 at t = 2, 3, 5: next is
    // 1, 0, 0 -> H(1/3, 2/3) = log2 3 − 2/3. T = (4/7)·1 + (3/7)(log2 3 − 2/3) = 2/7 + (3/7)
    // log2 3.
    const double expected = 2.0 / 7.0 + 3.0 / 7.0 * std::log2(3.0);
    EXPECT_NEAR(transfer_entropy(kX, kY, binary()).value(), expected, 1e-12);
}

TEST(TransferEntropy, HandComputedReverseDirection) {
    // Y → X, term log2 [p(x+ | x, y) / p(x+ | x)] per transition:
    //   p(x+ | x): x = 0 -> next 1, 1, 0, 1 (3/4 ones); x = 1 -> next 1, 0, 0 (1/3 ones).
    //   t=0 (x0,y0 -> 1): 1 / (3/4)      t=6 (x0,y0 -> 1): 1 / (3/4)
    //   t=1 (x1,y0 -> 1): (1/2) / (1/3)  t=4 (x1,y0 -> 0): (1/2) / (2/3)
    //   t=2 (x1,y1 -> 0): 1 / (2/3)
    //   t=3 (x0,y1 -> 1): (1/2) / (3/4)  t=5 (x0,y1 -> 0): (1/2) / (1/4)
    // Sum of log2: 2(2 − L) + 2(L − 1) + (L − 2) + (1 − L) + 1 = 2 (L = log2 3), so T = 2/7.
    EXPECT_NEAR(transfer_entropy(kY, kX, binary()).value(), 2.0 / 7.0, 1e-12);
}

TEST(TransferEntropy, GapsAreNotBridged) {
    // An absent x_t removes transition t; an absent y_t removes t − 1 and t. Splitting kX/kY
    // at index 4 (y_4 absent) leaves transitions 0, 1, 2 and 4, 5, 6 minus t = 3 and t = 4.
    Series x = kX, y = kY;
    y[4] = std::nullopt;
    const auto result = transfer_entropy_with_surrogates(x, y, binary());
    EXPECT_EQ(result.transitions, 5u);
    // Still deterministic: p(y+ | y, x) = 1, so T = H(Y+ | Y) over t = 0, 1, 2, 5, 6:
    // y_t = 0 at t = 0, 1, 6 -> next 0, 1, 0: H(1/3) = log2 3 − 2/3; y_t = 1 at t = 2, 5 -> next
    // 1, 0: 1 bit. T = (3/5)(log2 3 − 2/3) + 2/5 = (3/5) log2 3.
    EXPECT_NEAR(result.value.value(), 0.6 * std::log2(3.0), 1e-12);
}

/// x_t uniform, y_t = x_{t−1}² + small noise: information flows from x to y only.
struct Driven {
    Series x, y;
};
Driven driven(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    Driven d;
    double previous = unit(rng);
    for (std::size_t t = 0; t < n; ++t) {
        const double x = unit(rng);
        d.x.push_back(x);
        d.y.push_back(previous * previous + 0.05 * (unit(rng) - 0.5));
        previous = x;
    }
    return d;
}

TEST(TransferEntropy, DrivenSeriesStandsOutFromItsSurrogates) {
    const Driven d = driven(2000, 11);
    TransferEntropyOptions o;
    o.bins = 4;
    o.surrogates = 50;
    o.seed = 5;
    const auto forward = transfer_entropy_with_surrogates(d.x, d.y, o);
    const auto backward = transfer_entropy_with_surrogates(d.y, d.x, o);
    ASSERT_TRUE(forward.value && forward.surrogate_mean && forward.surrogate_sd);
    ASSERT_TRUE(backward.value && backward.surrogate_mean && backward.surrogate_sd);
    EXPECT_EQ(forward.surrogates, 50);
    EXPECT_EQ(forward.transitions, 1999u);
    // x → y: y's bin is nearly a function of x's previous bin (up to 2 bits); the surrogates
    // carry only the estimator's small-sample bias.
    EXPECT_GT(forward.value.value(), 0.5);
    EXPECT_GT(forward.value.value(),
              forward.surrogate_mean.value() + 10.0 * forward.surrogate_sd.value());
    EXPECT_NEAR(forward.p_value.value(), 1.0 / 51.0, 1e-12); // no surrogate reaches it
    // y → x: x is independent of the past, so TE is at the surrogate level.
    EXPECT_LT(std::abs(backward.value.value() - backward.surrogate_mean.value()),
              4.0 * backward.surrogate_sd.value());
    EXPECT_GT(backward.p_value.value(), 0.01);
}

TEST(TransferEntropy, IndependentSeriesAreAtTheSurrogateLevel) {
    std::mt19937_64 rng(17);
    Series x, y;
    for (int t = 0; t < 1500; ++t) {
        x.push_back(unit(rng));
        y.push_back(unit(rng));
    }
    TransferEntropyOptions o;
    o.surrogates = 50;
    for (const auto& [source, target] : {std::pair{&x, &y}, std::pair{&y, &x}}) {
        const auto r = transfer_entropy_with_surrogates(*source, *target, o);
        EXPECT_LT(std::abs(r.value.value() - r.surrogate_mean.value()),
                  4.0 * r.surrogate_sd.value());
        EXPECT_GT(r.surrogate_mean.value(), 0.0); // the plug-in bias the surrogates reveal
    }
}

TEST(TransferEntropy, SurrogatesAreReproducibleFromTheSeed) {
    const Driven d = driven(300, 2);
    TransferEntropyOptions o;
    o.surrogates = 20;
    o.seed = 99;
    const auto a = transfer_entropy_with_surrogates(d.y, d.x, o);
    const auto b = transfer_entropy_with_surrogates(d.y, d.x, o);
    EXPECT_EQ(a.surrogate_mean, b.surrogate_mean);
    EXPECT_EQ(a.surrogate_sd, b.surrogate_sd);
    o.seed = 100;
    const auto c = transfer_entropy_with_surrogates(d.y, d.x, o);
    EXPECT_NE(a.surrogate_mean, c.surrogate_mean);
    EXPECT_EQ(a.value, c.value); // the real estimate does not depend on the seed
}

TEST(TransferEntropy, LongerHistoriesWork) {
    // y_{t+1} = x_{t−1} (a lag of two): with l = 1 the source's last value says nothing about
    // the target's next; with l = 2 the older value is in the history and TE jumps.
    std::mt19937_64 rng(8);
    Series x, y = {0.0, 0.0};
    for (int t = 0; t < 1000; ++t)
        x.push_back(static_cast<double>(rng() % 2));
    for (int t = 2; t < 1000; ++t)
        y.push_back(*x[t - 2]);
    TransferEntropyOptions o;
    o.bins = 2;
    o.surrogates = 0;
    const double lag_one = transfer_entropy(x, y, o).value();
    o.source_history = 2;
    const double lag_two = transfer_entropy(x, y, o).value();
    EXPECT_LT(lag_one, 0.02);
    EXPECT_GT(lag_two, 0.95); // ≈ H(Y+ | Y) ≈ 1 bit
}

TEST(TransferEntropy, ConstantTargetCarriesNothing) {
    const Series x = series({0, 1, 0, 1, 1, 0});
    const Series y = series({2, 2, 2, 2, 2, 2});
    EXPECT_EQ(transfer_entropy(x, y, binary()).value(), 0.0);
}

TEST(TransferEntropy, RoundingNoiseIsNotInformation) {
    // Bar lengths of a quantised take: 2.4 s give or take an ulp from the subtraction of bar
    // lines. Binning that 1e-15 s range into 4 bins would invent structure; it is constant, so
    // TE and every surrogate are 0.
    Series x, y;
    for (int b = 1; b < 40; ++b) {
        x.push_back((2.4 * (b + 1)) - (2.4 * b));
        y.push_back((2.4 * (b + 2)) - (2.4 * (b + 1)));
    }
    TransferEntropyOptions o;
    o.surrogates = 20;
    const auto r = transfer_entropy_with_surrogates(x, y, o);
    EXPECT_EQ(r.value.value(), 0.0);
    EXPECT_EQ(r.surrogate_mean.value(), 0.0);
    EXPECT_EQ(r.surrogate_sd.value(), 0.0);
    EXPECT_EQ(r.p_value.value(), 1.0); // every surrogate reaches 0: no evidence of flow
}

TEST(TransferEntropy, TooShortOrEmptyIsReported) {
    TransferEntropyOptions o;
    o.surrogates = 10;
    const auto empty = transfer_entropy_with_surrogates({}, {}, o);
    EXPECT_EQ(empty.value.reason(), Reason::too_few_bars);
    EXPECT_EQ(empty.surrogate_mean.reason(), Reason::too_few_bars);
    EXPECT_EQ(empty.p_value.reason(), Reason::too_few_bars);
    const Series one = series({1.0});
    EXPECT_EQ(transfer_entropy(one, one, o).reason(), Reason::too_few_bars);
    const Series holes = {1.0, std::nullopt, 2.0, std::nullopt};
    EXPECT_EQ(transfer_entropy(holes, holes, o).reason(), Reason::too_few_bars);
}

TEST(TransferEntropy, RejectsBadOptions) {
    const Series a = series({1, 2, 3}), b = series({1, 2});
    EXPECT_THROW(transfer_entropy(a, b, {}), std::invalid_argument);
    const auto with = [](auto change) {
        TransferEntropyOptions o;
        change(o);
        return o;
    };
    EXPECT_THROW(transfer_entropy(a, a, with([](auto& o) { o.bins = 1; })), std::invalid_argument);
    EXPECT_THROW(transfer_entropy(a, a, with([](auto& o) { o.target_history = 0; })),
                 std::invalid_argument);
    EXPECT_THROW(transfer_entropy(a, a, with([](auto& o) { o.surrogates = -1; })),
                 std::invalid_argument);
    EXPECT_THROW(transfer_entropy(a, a, with([](auto& o) {
                                      o.bins = 64;
                                      o.target_history = 8;
                                      o.source_history = 8;
                                  })),
                 std::invalid_argument);
}

} // namespace
} // namespace duet::metrics
