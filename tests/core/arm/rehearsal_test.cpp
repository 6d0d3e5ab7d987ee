// A whole rehearsal in real time: a bundled melody accompanied by the real engine (offline,
// anticipating, as the accompanist plugin does with the arm in the chain), its cue stream sent as
// it would arrive live to the arm driver in robot mode, over the real RTDE client, to an emulated
// UR controller on loopback. Every chord must be struck by the emulated hand with no protective
// stop and no limit tripped; the test reports how the command stream met the controller's clock and
// how far each stroke landed from its time.
#include "../robot/limiter_fixture.hpp"
#include "../robot/rendered_take.hpp"
#include "arm/arm_driver.hpp"
#include "loopback_controller.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace duet::arm {
namespace {

using namespace std::chrono_literals;
using duet::test::eventually;

#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kStrokes = 8; // the instrumented control loop is many times slower
#else
constexpr std::size_t kStrokes = 1000;
#endif

TEST(Rehearsal, EveryChordOfATakeIsStruckThroughRtdeOnTime) {
    robot::test::LimiterWorld world;
    test::LoopbackController controller(world.model, world.keyboard, world.start);
    ArmDriverSettings settings;
    settings.mode = ArmMode::Robot;
    settings.link.address = controller.address();
    settings.link.watchdog_frequency = 2.0; // lenient on a shared machine
    settings.stall_timeout = 2.0;
    ArmDriver driver(world.model, world.keyboard, settings);
    driver.start();
    ASSERT_TRUE(eventually([&] { return driver.status().state == LinkState::Running; }, 30s))
        << driver.message();

    // The accompanist gives the lead the arm asks for, rounded up to 10 ms.
    const double lead = std::ceil(driver.status().required_lead * 100.0) / 100.0;
    const robot::Take take = robot::first_strokes(robot::render("frere_jacques", lead), kStrokes);
    ASSERT_FALSE(take.cues.empty());

    // Cues arrive when a live accompanist would send them, from t0 on the driver's clock. Key
    // times are on the controller's clock: the driver measures the two against each other as
    // each state arrives.
    const double t0 = driver.now() + 0.5;
    const double controller_offset = driver.status().controller_offset;
    for (const robot::TimedCue& c : take.cues) {
        while (driver.now() < t0 + c.arrival)
            std::this_thread::sleep_for(1ms);
        ASSERT_TRUE(driver.post_cue({c.cue.chord, t0 + c.cue.sound_time}));
    }
    std::vector<robot::KeyEvent> keys;
    const double end = t0 + take.cues.back().cue.sound_time + 1.0;
    while (driver.now() < end) {
        for (const robot::KeyEvent& k : controller.keys())
            keys.push_back(k);
        std::this_thread::sleep_for(20ms);
    }
    for (const robot::KeyEvent& k : controller.keys())
        keys.push_back(k);

    // Each cue's three notes sounded, each note-on matched once, near its time.
    std::vector<char> used(keys.size(), 0);
    double sum = 0.0, worst = 0.0, signed_sum = 0.0;
    int matched = 0;
    for (const robot::TimedCue& c : take.cues) {
        const double intended = t0 + c.cue.sound_time;
        for (int note : world.keyboard.chord_notes(c.cue.chord)) {
            bool found = false;
            for (std::size_t i = 0; i < keys.size() && !found; ++i) {
                const double t = keys[i].time + controller_offset;
                if (used[i] || !keys[i].on || keys[i].note != note || t < intended - 0.2 ||
                    t > intended + 0.5)
                    continue;
                used[i] = 1;
                found = true;
                sum += std::abs(t - intended);
                signed_sum += t - intended;
                worst = std::max(worst, std::abs(t - intended));
                ++matched;
            }
            EXPECT_TRUE(found) << "note " << note << " of the cue sounding at " << c.cue.sound_time;
        }
    }
    const ArmStatus status = driver.status();
    const rtde::ArmEmulatorStatus emulated = controller.status();
    EXPECT_EQ(emulated.safety, rtde::SafetyMode::Normal) << emulated.last_stop;
    EXPECT_EQ(status.state, LinkState::Running) << driver.message();
    EXPECT_EQ(status.fault, robot::SafetyFault::None);
    EXPECT_EQ(status.connections, 1u);
    EXPECT_EQ(status.cues, take.cues.size());
    EXPECT_EQ(status.cues_dropped, 0u);

    // The figures (reported, not asserted: they measure this machine's scheduling).
    const rtde::CommandStreamStats& stream = emulated.command_stream;
    std::printf("rehearsal: %zu cues at lead %.2f s, %d notes matched; stroke error mean %+.1f ms, "
                "|error| mean %.1f ms, max %.1f ms\n",
                take.cues.size(), lead, matched, matched ? 1000.0 * signed_sum / matched : 0.0,
                matched ? 1000.0 * sum / matched : 0.0, 1000.0 * worst);
    std::printf("command stream over %llu servo cycles at 125 Hz: %llu repeated targets (%.2f %%), "
                "%llu overwritten, longest gap %llu cycles\n",
                static_cast<unsigned long long>(stream.servo_cycles),
                static_cast<unsigned long long>(stream.repeated_targets),
                stream.servo_cycles ? 100.0 * static_cast<double>(stream.repeated_targets) /
                                          static_cast<double>(stream.servo_cycles)
                                    : 0.0,
                static_cast<unsigned long long>(stream.overwritten_targets),
                static_cast<unsigned long long>(stream.longest_repeat));
    EXPECT_GT(stream.servo_cycles, 0u);
}

} // namespace
} // namespace duet::arm
