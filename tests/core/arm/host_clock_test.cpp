// The arm driver's simulation on the host's clock, live: the host posts the end of each of its
// periods without waiting (post_advance), and the control thread runs the cycles up to it. The
// tests play the host themselves, period by period, as the robot plugin's run() does: pop the
// keys the last periods brought, then post this period's end.
#include "../robot/limiter_fixture.hpp"
#include "arm/arm_driver.hpp"
#include "support/eventually.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace duet::arm {
namespace host_clock_test {

using namespace std::chrono_literals;
using duet::test::eventually;

constexpr double kRate = 48000.0;
constexpr std::uint64_t kPeriod = 1024;

/// A driver in simulation on the host's clock, and the host: frames run from where the driver's
/// clock stood when it switched, each period's keys popped before its end is posted.
class SteppedHost {
public:
    explicit SteppedHost(const robot::test::LimiterWorld& world)
        : driver_(std::make_unique<ArmDriver>(world.model, world.keyboard, settings())) {
        driver_->request_host_clock(true);
        driver_->start();
        started_ = eventually([&] {
            return driver_->host_clocked() && driver_->status().state == LinkState::Running;
        });
        origin_ = driver_->now();
    }

    bool started() const { return started_; }
    ArmDriver& driver() { return *driver_; }
    /// The host's time: the start of the period to run next.
    double now() const { return origin_ + static_cast<double>(frames_) / kRate; }
    double at(std::uint64_t frame) const { return origin_ + static_cast<double>(frame) / kRate; }
    std::uint64_t frames() const { return frames_; }

    /// One period of `frames`: pops the keys waiting (unless `pop` is false), posts the period's
    /// end, and (`wait`) waits for the control thread to reach it, as a host on a quiet machine
    /// would find it.
    bool step(std::uint64_t frames = kPeriod, bool pop = true, bool wait = true) {
        if (pop)
            pop_keys();
        frames_ += frames;
        const double end = now();
        driver_->post_advance(end);
        return !wait || eventually([&] { return driver_->now() >= end; });
    }
    /// Periods until the host's clock has passed `t`.
    bool step_past(double t, bool pop = true) {
        while (now() <= t)
            if (!step(kPeriod, pop))
                return false;
        return true;
    }
    void pop_keys() {
        robot::KeyEvent e;
        while (driver_->pop_key(e))
            keys_.push_back(e);
    }
    const std::vector<robot::KeyEvent>& keys() const { return keys_; }

private:
    static ArmDriverSettings settings() {
        ArmDriverSettings s;
        s.mode = ArmMode::Simulation;
        return s;
    }

    std::unique_ptr<ArmDriver> driver_;
    bool started_ = false;
    double origin_ = 0.0;
    std::uint64_t frames_ = 0;
    std::vector<robot::KeyEvent> keys_;
};

std::set<int> struck(const std::vector<robot::KeyEvent>& keys) {
    std::set<int> notes;
    for (const robot::KeyEvent& k : keys)
        if (k.on)
            notes.insert(k.note);
    return notes;
}

class ArmDriverHostClockTest : public ::testing::Test {
protected:
    robot::test::LimiterWorld world;
};

TEST_F(ArmDriverHostClockTest, TheCyclesRunUpToThePostedTargetAndNeverPastIt) {
    SteppedHost host(world);
    ASSERT_TRUE(host.started());
    ArmDriver& driver = host.driver();
    const double t0 = driver.now();
    const std::uint64_t cycles = driver.status().cycles;
    // Nothing posted: the steady clock does not move the simulation.
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(driver.status().cycles, cycles);
    EXPECT_EQ(driver.now(), t0);
    // Up to t0 + 20 ms: the cycles at 8 and 16 ms, returning at once.
    driver.post_advance(t0 + 0.020);
    ASSERT_TRUE(eventually([&] { return driver.now() == t0 + 0.020; }));
    EXPECT_EQ(driver.status().cycles, cycles + 2);
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(driver.status().cycles, cycles + 2);
    // A cycle on the target runs with the next step (after the cues of the period that begins
    // there), not with this one.
    driver.post_advance(t0 + 0.024);
    ASSERT_TRUE(eventually([&] { return driver.now() == t0 + 0.024; }));
    std::this_thread::sleep_for(20ms);
    EXPECT_EQ(driver.status().cycles, cycles + 2);
    driver.post_advance(t0 + 0.0241);
    ASSERT_TRUE(eventually([&] { return driver.status().cycles == cycles + 3; }));
    // Several posted before the thread looks: it runs up to the latest.
    driver.post_advance(t0 + 0.030);
    driver.post_advance(t0 + 0.050);
    ASSERT_TRUE(eventually([&] { return driver.now() == t0 + 0.050; }));
    EXPECT_EQ(driver.status().cycles, cycles + 6); // 32, 40 and 48 ms
    EXPECT_EQ(driver.status().keys_late, 0u);
}

TEST_F(ArmDriverHostClockTest, AKeyComputedTooLateForItsPeriodIsCounted) {
    SteppedHost host(world);
    ASSERT_TRUE(host.started());
    ArmDriver& driver = host.driver();
    const double lead = driver.status().required_lead;
    ASSERT_TRUE(host.step_past(host.now() + 0.2));
    // On time: each period's keys are there when the next period pops them.
    const double arrival = host.at(host.frames() + 100);
    ASSERT_TRUE(host.step());
    ASSERT_TRUE(driver.post_cue({music::Chord::F, arrival + lead + 0.1}, arrival));
    ASSERT_TRUE(host.step_past(arrival + lead + 1.0));
    host.pop_keys();
    const auto f = world.keyboard.chord_notes(music::Chord::F);
    EXPECT_EQ(struck(host.keys()), std::set<int>(f.begin(), f.end()));
    EXPECT_EQ(driver.status().keys_late, 0u);
    const std::size_t on_time = host.keys().size();
    // The host runs on while nobody pops the keys (as when the control thread falls behind the
    // host's periods): each key, popped two periods or more after its own, is counted.
    const double second = host.at(host.frames() + 100);
    ASSERT_TRUE(host.step());
    ASSERT_TRUE(driver.post_cue({music::Chord::C, second + lead + 0.1}, second));
    ASSERT_TRUE(host.step_past(second + lead + 1.0, false));
    host.pop_keys();
    const std::size_t late = host.keys().size() - on_time;
    EXPECT_GE(late, 6u); // C E G, struck and released
    EXPECT_EQ(driver.status().keys_late, late);
}

TEST_F(ArmDriverHostClockTest, TheKeysFollowTheCuesWhereverTheClockStarted) {
    // Two hosts that ran for other times before the cue, a period apart (8 ms cycles are 384
    // frames: the cue falls at another phase of the cycles that began with each clock), as a
    // live plugin, activated before the take, and an offline render, from frame 0: the same
    // cue, relative to its arrival, strikes the same keys at the same times.
    std::vector<std::vector<double>> relative;
    std::vector<std::set<int>> notes;
    for (const std::uint64_t idle : {std::uint64_t{24000}, std::uint64_t{25024}}) {
        SteppedHost host(world);
        ASSERT_TRUE(host.started());
        const double lead = host.driver().status().required_lead;
        ASSERT_TRUE(host.step(77)); // another phase of the periods against the cycles
        while (host.frames() < idle)
            ASSERT_TRUE(host.step());
        const double arrival = host.at(host.frames() + 300);
        ASSERT_TRUE(host.driver().post_cue({music::Chord::G, arrival + lead + 0.05}, arrival));
        ASSERT_TRUE(host.step_past(arrival + lead + 1.0));
        host.pop_keys();
        EXPECT_EQ(host.driver().status().keys_late, 0u);
        std::vector<double> times;
        for (const robot::KeyEvent& k : host.keys())
            times.push_back(k.time - arrival);
        relative.push_back(times);
        notes.push_back(struck(host.keys()));
    }
    const auto g = world.keyboard.chord_notes(music::Chord::G);
    EXPECT_EQ(notes[0], std::set<int>(g.begin(), g.end()));
    EXPECT_EQ(notes[0], notes[1]);
    ASSERT_EQ(relative[0].size(), relative[1].size());
    for (std::size_t i = 0; i < relative[0].size(); ++i)
        EXPECT_NEAR(relative[0][i], relative[1][i], 1e-9) << i;
}

} // namespace host_clock_test
} // namespace duet::arm
