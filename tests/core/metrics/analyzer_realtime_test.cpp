// The live analyzer must not allocate after construction (it runs in a meter plugin's run()):
// the shared counter counts the allocations made while a take is fed and queried.
#include "allocation/allocation_counter.hpp"
#include "metrics/analyzer.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace duet::metrics {
namespace {

TEST(AnalyzerRealTime, FeedingAndQueryingDoNotAllocate) {
    AnalyzerConfig config;
    config.grid = BarGrid::from_tempo(120.0, 4);
    config.bar_capacity = 64;
    config.keystroke_capacity = 512;
    Analyzer analyzer(config);

    std::size_t during = 0;
    double sink = 0.0;
    {
        const duet::test::CountAllocations counter;
        for (int pass = 0; pass < 2; ++pass) { // the second pass runs after reset()
            for (int b = 0; b < 80; ++b) {     // past the bar capacity, on purpose
                const double line = 2.0 * b;
                analyzer.add_onset(Voice::partner, line - 0.02);
                analyzer.add_onset(Voice::partner, line - 0.01); // same chord
                for (int beat = 0; beat < 4; ++beat)
                    analyzer.add_onset(Voice::human, line + 0.5 * beat);
                analyzer.advance(line + 1.9);
                const BarResult bar = analyzer.bar(static_cast<std::size_t>(b) + 1);
                const Summary s = analyzer.summary();
                sink += bar.time_gap.value_or(0.0) + s.phase_locking.value_or(0.0) +
                        s.entropy.value_or(0.0) + static_cast<double>(analyzer.matches().size());
            }
            analyzer.finish();
            sink += analyzer.summary().mae.value_or(0.0);
            analyzer.reset();
        }
        during = counter.count();
    }
    EXPECT_EQ(during, 0u);
    EXPECT_GT(sink, 0.0);

    // The counter does count: a vector allocates.
    const duet::test::CountAllocations check;
    std::vector<int> v(10);
    EXPECT_GT(check.count(), 0u);
    EXPECT_EQ(v.size(), 10u);
}

} // namespace
} // namespace duet::metrics
