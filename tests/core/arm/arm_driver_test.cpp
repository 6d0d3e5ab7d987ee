// The arm driver's control thread in its three modes: the simulated arm, the emulator in
// process, and a "robot" that is an emulated controller on loopback the test can kill, stall and
// bring back. Everything goes through the real RTDE client and the control program's emulation.
#include "../robot/limiter_fixture.hpp"
#include "arm/arm_driver.hpp"
#include "loopback_controller.hpp"
#include "rtde/arm_emulator.hpp"
#include "rtde/controller_clock.hpp"
#include "rtde/controller_server.hpp"
#include "rtde/dashboard_server.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace duet::arm {
namespace {

using namespace std::chrono_literals;
using duet::test::eventually;
using test::LoopbackController;
using ::testing::HasSubstr;

/// Settings lenient enough for a loaded machine: the watchdog gives Duet half a second.
ArmDriverSettings lenient(ArmMode mode) {
    ArmDriverSettings s;
    s.mode = mode;
    s.link.watchdog_frequency = 2.0;
    s.link.timeout = 5000ms;
    s.stall_timeout = 2.0;
    s.backoff_initial = 0.05;
    s.backoff_maximum = 0.2;
    return s;
}

std::set<int> notes_on(const std::vector<robot::KeyEvent>& events) {
    std::set<int> notes;
    for (const robot::KeyEvent& e : events)
        if (e.on)
            notes.insert(e.note);
    return notes;
}

class ArmDriverTest : public ::testing::Test {
protected:
    robot::test::LimiterWorld world;

    std::unique_ptr<ArmDriver> make(ArmDriverSettings settings) {
        auto driver = std::make_unique<ArmDriver>(world.model, world.keyboard, settings);
        driver->on_change([this](LinkState state, std::string_view why) {
            const std::lock_guard lock(mutex);
            changes.push_back(std::string(describe(state)) + ": " + std::string(why));
        });
        driver->start();
        return driver;
    }

    bool running(const ArmDriver& driver) {
        return eventually([&] { return driver.status().state == LinkState::Running; }, 30s);
    }

    /// Cues `chord` to sound a second after the required lead from now, and collects the key
    /// events until its three notes sounded (or 20 s passed).
    std::vector<robot::KeyEvent> strike(ArmDriver& driver, music::Chord chord) {
        const double sound = driver.now() + driver.status().required_lead + 1.0;
        EXPECT_TRUE(driver.post_cue({chord, sound}));
        std::vector<robot::KeyEvent> events;
        const auto expected = world.keyboard.chord_notes(chord);
        eventually([&] {
            robot::KeyEvent e;
            while (driver.pop_key(e))
                events.push_back(e);
            const std::set<int> on = notes_on(events);
            return std::all_of(expected.begin(), expected.end(),
                               [&](int n) { return on.count(n) > 0; });
        });
        intended = sound;
        return events;
    }

    std::string log() {
        const std::lock_guard lock(mutex);
        std::string all;
        for (const std::string& c : changes)
            all += c + "\n";
        return all;
    }

    std::mutex mutex;
    std::vector<std::string> changes;
    double intended = 0.0;
};

void expect_chord_sounded_on_time(const std::vector<robot::KeyEvent>& events,
                                  const robot::Keyboard& keyboard, music::Chord chord,
                                  double intended) {
    const auto expected = keyboard.chord_notes(chord);
    for (int note : expected) {
        const auto hit = std::find_if(events.begin(), events.end(), [&](const robot::KeyEvent& e) {
            return e.on && e.note == note;
        });
        ASSERT_NE(hit, events.end()) << "note " << note << " never sounded";
        // The planner aims every stroke at its cue's time; the driver's clock is the tick
        // schedule, so what is checked here is the plan, not the machine's speed.
        EXPECT_NEAR(hit->time, intended, 0.06) << "note " << note;
    }
}

TEST_F(ArmDriverTest, TheSimulatedArmStrikesACuedChordOnTime) {
    auto driver = make(lenient(ArmMode::Simulation));
    ASSERT_TRUE(running(*driver)) << log();
    const ArmStatus status = driver->status();
    EXPECT_EQ(status.mode, ArmMode::Simulation);
    EXPECT_DOUBLE_EQ(status.period, 0.008);
    EXPECT_GT(status.required_lead, 0.3);
    const auto events = strike(*driver, music::Chord::F);
    expect_chord_sounded_on_time(events, world.keyboard, music::Chord::F, intended);
    EXPECT_EQ(driver->status().cues, 1u);
    EXPECT_EQ(driver->status().targets_sent, 0u); // no network in simulation
}

TEST_F(ArmDriverTest, TheEmulatorInProcessStrikesTheChordThroughRtde) {
    auto driver = make(lenient(ArmMode::Emulator));
    ASSERT_TRUE(running(*driver)) << log();
    EXPECT_THAT(driver->message(), HasSubstr("at 125 Hz"));
    const auto events = strike(*driver, music::Chord::G);
    expect_chord_sounded_on_time(events, world.keyboard, music::Chord::G, intended);
    const ArmStatus status = driver->status();
    EXPECT_EQ(status.connections, 1u);
    EXPECT_GT(status.targets_sent, 100u);
}

TEST_F(ArmDriverTest, TheEmergencyStopEndsTheProgramAndItsReleaseRestartsIt) {
    auto driver = make(lenient(ArmMode::Emulator));
    ASSERT_TRUE(running(*driver)) << log();
    driver->set_emergency_stop(true);
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::EmergencyStop; }));
    // Cues while stopped are refused, not kept for later.
    const std::uint64_t dropped = driver->status().cues_dropped;
    driver->post_cue({music::Chord::C, driver->now() + 2.0});
    EXPECT_TRUE(eventually([&] { return driver->status().cues_dropped == dropped + 1; }));
    const std::uint64_t sent = driver->status().targets_sent;
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(driver->status().targets_sent, sent); // nothing more goes to the arm
    driver->set_emergency_stop(false);
    ASSERT_TRUE(running(*driver)) << log();
    EXPECT_EQ(driver->status().connections, 1u); // the same connection, a new program
    const auto events = strike(*driver, music::Chord::Am);
    expect_chord_sounded_on_time(events, world.keyboard, music::Chord::Am, intended);
}

TEST_F(ArmDriverTest, AKilledControllerIsReconnectedWhenItComesBack) {
    auto controller =
        std::make_unique<LoopbackController>(world.model, world.keyboard, world.start);
    const ControllerAddress address = controller->address();
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = address;
    auto driver = make(settings);
    ASSERT_TRUE(running(*driver)) << log();
    ASSERT_TRUE(eventually([&] { return driver->status().targets_sent > 50; }));

    controller->kill();
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::Reconnecting; }))
        << log();
    // Nothing is sent once the loss is seen, and the driver keeps taking (and refusing) cues.
    const std::uint64_t sent = driver->status().targets_sent;
    EXPECT_TRUE(driver->post_cue({music::Chord::C, driver->now() + 2.0}));
    std::this_thread::sleep_for(200ms);
    EXPECT_EQ(driver->status().targets_sent, sent);
    EXPECT_GE(driver->status().failed_connections, 1u);
    EXPECT_THAT(log(),
                HasSubstr("lost the connection to 127.0.0.1:" + std::to_string(address.rtde_port)));

    controller = std::make_unique<LoopbackController>(world.model, world.keyboard, world.start,
                                                      address.rtde_port, address.script_port);
    ASSERT_TRUE(eventually([&] { return driver->status().connections == 2; }, 30s)) << log();
    ASSERT_TRUE(running(*driver));
    // A robot's keys are heard on the robot's side (here, the emulated keyboard).
    driver->post_cue({music::Chord::Dm, driver->now() + driver->status().required_lead + 0.5});
    std::vector<robot::KeyEvent> heard;
    const auto expected = world.keyboard.chord_notes(music::Chord::Dm);
    EXPECT_TRUE(eventually([&] {
        for (const robot::KeyEvent& e : controller->keys())
            heard.push_back(e);
        const std::set<int> on = notes_on(heard);
        return std::all_of(expected.begin(), expected.end(),
                           [&](int n) { return on.count(n) > 0; });
    })) << log();
    EXPECT_EQ(controller->status().safety, rtde::SafetyMode::Normal);
}

TEST_F(ArmDriverTest, AProtectiveStopWaitsForAResetThatUnlocksItThroughTheDashboard) {
    LoopbackController controller(world.model, world.keyboard, world.start);
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = controller.address();
    auto driver = make(settings);
    ASSERT_TRUE(running(*driver)) << log();
    controller.collide();
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::ProtectiveStop; }))
        << log();
    std::this_thread::sleep_for(200ms);
    EXPECT_EQ(driver->status().state, LinkState::ProtectiveStop); // it waits to be told
    driver->request_reset();
    ASSERT_TRUE(running(*driver)) << log();
    EXPECT_EQ(controller.status().safety, rtde::SafetyMode::Normal);
    EXPECT_THAT(log(), HasSubstr("protective stop unlocked"));
    EXPECT_EQ(driver->status().connections, 1u); // the same connection, a new program
}

TEST_F(ArmDriverTest, AProgramStoppedOnTheControllerIsAFaultUntilAResetRestartsIt) {
    LoopbackController controller(world.model, world.keyboard, world.start);
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = controller.address();
    auto driver = make(settings);
    ASSERT_TRUE(running(*driver)) << log();
    controller.stop_program();
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::Fault; })) << log();
    EXPECT_THAT(driver->message(), HasSubstr("the control program stopped on the controller"));
    // Nothing goes to the arm, cues are refused, and it waits to be told.
    const std::uint64_t sent = driver->status().targets_sent;
    const std::uint64_t dropped = driver->status().cues_dropped;
    driver->post_cue({music::Chord::C, driver->now() + 2.0});
    EXPECT_TRUE(eventually([&] { return driver->status().cues_dropped == dropped + 1; }));
    std::this_thread::sleep_for(200ms);
    EXPECT_EQ(driver->status().state, LinkState::Fault);
    EXPECT_EQ(driver->status().targets_sent, sent);
    EXPECT_EQ(controller.status().last_stop, "stopped on the teach pendant");
    const std::uint64_t started = controller.status().programs_started;
    driver->request_reset();
    ASSERT_TRUE(running(*driver)) << log();
    EXPECT_THAT(driver->message(), HasSubstr("running again"));
    EXPECT_GT(controller.status().programs_started, started);
    EXPECT_EQ(driver->status().connections, 1u); // the same connection, a new program
    EXPECT_TRUE(eventually([&] { return driver->status().targets_sent > sent + 50; })) << log();
}

TEST_F(ArmDriverTest, TheEmergencyStopWhileDisconnectedHoldsOffTheAttemptsUntilReleased) {
    ControllerAddress address;
    {
        LoopbackController gone(world.model, world.keyboard, world.start);
        address = gone.address();
    }
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = address;
    settings.auto_reconnect = false;
    auto driver = make(settings);
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::Disconnected; }))
        << log();
    driver->set_emergency_stop(true);
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::EmergencyStop; }))
        << log();
    EXPECT_EQ(driver->message(), "emergency stop");
    // A reset while stopped tries no connection.
    LoopbackController controller(world.model, world.keyboard, world.start, address.rtde_port,
                                  address.script_port);
    driver->request_reset();
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(driver->status().state, LinkState::EmergencyStop);
    EXPECT_EQ(driver->status().failed_connections, 1u);
    EXPECT_EQ(driver->status().connections, 0u);
    driver->set_emergency_stop(false);
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::Disconnected; }))
        << log();
    EXPECT_EQ(driver->message(), "emergency stop released");
    driver->request_reset();
    ASSERT_TRUE(running(*driver)) << log();
    EXPECT_EQ(driver->status().connections, 1u);
}

TEST_F(ArmDriverTest, ARefusedConnectionWaitsForAResetWithoutAutoReconnect) {
    // A port nobody listens on: a controller that was just switched off.
    ControllerAddress address;
    {
        LoopbackController gone(world.model, world.keyboard, world.start);
        address = gone.address();
    }
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = address;
    settings.auto_reconnect = false;
    auto driver = make(settings);
    ASSERT_TRUE(eventually([&] { return driver->status().state == LinkState::Disconnected; }))
        << log();
    EXPECT_THAT(driver->message(), HasSubstr("cannot drive the arm at 127.0.0.1:"));
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(driver->status().failed_connections, 1u); // no retry without being asked

    LoopbackController controller(world.model, world.keyboard, world.start, address.rtde_port,
                                  address.script_port);
    driver->request_reset();
    ASSERT_TRUE(running(*driver)) << log();
    EXPECT_EQ(driver->status().connections, 1u);
}

TEST_F(ArmDriverTest, AControllerThatStallsTooLongIsDroppedAndReconnected) {
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.stall_timeout = 0.3;
    LoopbackController controller(world.model, world.keyboard, world.start, 0, 0,
                                  {.at_cycle = 400, .duration = 1500ms});
    settings.link.address = controller.address();
    auto driver = make(settings);
    ASSERT_TRUE(running(*driver)) << log();
    ASSERT_TRUE(eventually([&] { return driver->status().failed_connections == 1; }, 30s)) << log();
    EXPECT_THAT(log(), HasSubstr("sent no state for"));
    ASSERT_TRUE(eventually([&] { return driver->status().connections == 2; }, 30s)) << log();
}

TEST_F(ArmDriverTest, AMalformedPackageDropsTheConnectionWithAClearMessageAndItReconnects) {
    LoopbackController controller(world.model, world.keyboard, world.start, 0, 0, {}, 300);
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = controller.address();
    auto driver = make(settings);
    ASSERT_TRUE(eventually([&] { return driver->status().connections >= 2; }, 30s)) << log();
    EXPECT_THAT(log(), HasSubstr("less than its own 3-byte header"));
    EXPECT_GE(driver->status().failed_connections, 1u);
}

TEST_F(ArmDriverTest, ASecondDuetIsRefusedTheInputsTheFirstHolds) {
    LoopbackController controller(world.model, world.keyboard, world.start);
    ArmDriverSettings settings = lenient(ArmMode::Robot);
    settings.link.address = controller.address();
    settings.auto_reconnect = false;
    auto first = make(settings);
    ASSERT_TRUE(running(*first)) << log();
    auto second = make(settings);
    ASSERT_TRUE(eventually([&] { return second->status().state == LinkState::Disconnected; }))
        << log();
    EXPECT_THAT(second->message(), HasSubstr("IN_USE"));
    EXPECT_EQ(first->status().state, LinkState::Running); // the first one goes on undisturbed
}

TEST_F(ArmDriverTest, NewServoSettingsRemeasureTheLeadAndUnusableOnesAreRefused) {
    auto driver = make(lenient(ArmMode::Simulation));
    ASSERT_TRUE(running(*driver)) << log();
    const double lead = driver->status().required_lead;
    // A longer lookahead delays the stroke: the arm asks for more lead.
    driver->request_servo(0.04, 300.0);
    ASSERT_TRUE(eventually([&] {
        return driver->status().state == LinkState::Running &&
               driver->status().required_lead > lead + 0.005;
    })) << log();
    const double longer = driver->status().required_lead;
    // Too long a lookahead for the stroke to reach the keys: refused, the last settings kept.
    driver->request_servo(0.2, 300.0);
    ASSERT_TRUE(eventually([&] {
        return log().find("servo settings refused") != std::string::npos &&
               driver->status().state == LinkState::Running;
    })) << log();
    EXPECT_DOUBLE_EQ(driver->status().required_lead, longer);
    EXPECT_THAT(log(), HasSubstr("sounds no note"));
}

TEST_F(ArmDriverTest, SwitchingModesStopsOneArmAndStartsTheOther) {
    auto driver = make(lenient(ArmMode::Simulation));
    ASSERT_TRUE(running(*driver)) << log();
    driver->request_mode(ArmMode::Emulator);
    ASSERT_TRUE(eventually(
        [&] {
            const ArmStatus s = driver->status();
            return s.mode == ArmMode::Emulator && s.state == LinkState::Running;
        },
        30s))
        << log();
    driver->request_rate(500.0);
    ASSERT_TRUE(eventually(
        [&] {
            const ArmStatus s = driver->status();
            return s.period == 0.002 && s.state == LinkState::Running;
        },
        30s))
        << log();
    EXPECT_THAT(driver->message(), HasSubstr("at 500 Hz"));
}

TEST(AddressRequest, CarriesAnAddressThroughTheRingAndRefusesAnOverlongHost) {
    AddressRequest request;
    ASSERT_TRUE(AddressRequest::from({"ur5.local", 30004, 30003, 29999}, request));
    EXPECT_EQ(request.address(), (ControllerAddress{"ur5.local", 30004, 30003, 29999}));
    EXPECT_FALSE(AddressRequest::from({std::string(200, 'x'), 1, 2, 3}, request));
    EXPECT_FALSE(AddressRequest::from({"", 1, 2, 3}, request));
}

} // namespace
} // namespace duet::arm
