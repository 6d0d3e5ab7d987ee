// Inference must not touch the heap: the shared counter (operator new, and every malloc under
// AddressSanitizer, which catches Eigen's allocations) counts around the inference calls.
#include "allocation/allocation_counter.hpp"
#include "model/lstm_chord_model.hpp"
#include "model/template_chord_model.hpp"
#include "random_model.hpp"

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include <gtest/gtest.h>

namespace duet::model {
namespace {

using duet::test::CountAllocations;

// The counter itself must see an allocation, or a zero below would prove nothing.
TEST(Allocation, CounterSeesNewAndMalloc) {
    {
        CountAllocations counter;
        int* volatile boxed = new int(3); // volatile: an optimised build may drop the pair
        delete boxed;
        EXPECT_GE(counter.count(), 1);
    }
    if (!duet::test::counts_malloc())
        GTEST_SKIP() << "malloc is counted only under AddressSanitizer (the ./run test build)";
    CountAllocations counter;
    void* volatile raw = std::malloc(64); // volatile: the compiler may not drop the pair
    std::free(raw);
    EXPECT_EQ(counter.count(), 1);
    CountAllocations eigen_counter;
    Eigen::VectorXf buffer = Eigen::VectorXf::Ones(100); // Eigen's aligned_malloc
    const std::size_t counted = eigen_counter.count();
    EXPECT_EQ(counted, 1);
    EXPECT_EQ(buffer.sum(), 100.0F);
}

TEST(Allocation, LstmInferenceAllocatesNothing) {
    LstmChordModel model(test::random_weights({80, 2, true}, 5));
    std::mt19937 rng(2);
    const music::BarTokens bar = test::random_bar(rng);
    ChordProbabilities full{};
    ChordProbabilities incremental{};
    music::Chord chord{};

    CountAllocations counter;
    full = model.predict(bar, music::Chord::G);
    model.reset(music::Chord::C);
    for (music::Token token : bar) {
        model.push(token);
        incremental = model.probabilities();
    }
    chord = model.chord();
    const std::size_t counted = counter.count();

    EXPECT_EQ(counted, 0);
    EXPECT_NEAR(full[0] + full[1] + full[2] + full[3] + full[4] + full[5] + full[6], 1.0F, 1e-5F);
    EXPECT_EQ(chord, most_likely(incremental));
}

TEST(Allocation, TemplateInferenceAllocatesNothing) {
    // C C E E G G - - D D F F A A B B: every triad covers 6 steps, so all tie at 1/7 and the
    // tie goes to the previous chord.
    TemplateChordModel model;
    const music::BarTokens bar = {1, 1, 5, 5, 8, 8, 0, 0, 3, 3, 6, 6, 10, 10, 12, 12};
    ChordProbabilities incremental{};

    CountAllocations counter;
    const ChordProbabilities full = model.predict(bar, std::nullopt);
    model.reset(music::Chord::Am);
    for (music::Token token : bar) {
        model.push(token);
        incremental = model.probabilities();
    }
    const music::Chord chord = model.chord();
    const std::size_t counted = counter.count();

    EXPECT_EQ(counted, 0);
    EXPECT_EQ(full, incremental);
    EXPECT_EQ(chord, music::Chord::Am);
    for (float p : incremental)
        EXPECT_FLOAT_EQ(p, 1.0F / 7);
}

} // namespace
} // namespace duet::model
