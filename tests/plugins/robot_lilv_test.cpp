// The Duet Robot in the product's LV2 host (host::Instance through Lv2TestHost, the bundle from
// the build tree), run in real time: the emulated and the real controller keep the steady clock,
// so the host paces its periods to it (the simulated arm keeps the host's clock, stepped by each
// period). Cues go in as MIDI, the simulated or emulated hand's keys come out as MIDI,
// and the arm is driven in all three modes — the last through the real RTDE client against an
// emulated controller on loopback that the test kills and brings back.
#include "../core/arm/loopback_controller.hpp"
#include "lv2_test_host.hpp"
#include "midi/cue_lead.hpp"
#include "robot/keyboard.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_controller.hpp"
#include "robot/robot_model.hpp"
#include "robot_uris.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <lv2/atom/forge.h>
#include <lv2/midi/midi.h>
#include <lv2/patch/patch.h>

namespace duet::test {
namespace {

namespace robot_plugin = plugins::robot;
namespace symbols = plugins::robot::symbols;
namespace statuses = plugins::robot::statuses;
using ::testing::HasSubstr;

constexpr double rate = 48000.0;
constexpr std::uint32_t period = 256;

Lv2TestHost::Options options() {
    Lv2TestHost::Options o;
    o.sample_rate = rate;
    o.block_length = period;
    return o;
}

/// Runs the host in real time: each period when the wall clock reaches it (`slowdown` times
/// slower than real time: 2, half speed).
class RealTimeHost {
public:
    explicit RealTimeHost(double slowdown = 1.0)
        : host(robot_plugin::uris::plugin, options()), slowdown_(slowdown) {}

    /// Runs periods until `done` or `seconds` of the host's clock have passed; whether it held.
    bool run_until(const std::function<bool()>& done, double seconds = 30.0) {
        const std::uint64_t end = host.clock() + static_cast<std::uint64_t>(seconds * rate);
        while (host.clock() < end) {
            if (done())
                return true;
            run(period);
        }
        return done();
    }
    void run_for(double seconds) {
        run_until([] { return false; }, seconds);
    }
    void run(std::uint32_t frames) {
        const auto due =
            start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(host.clock() / rate * slowdown_));
        std::this_thread::sleep_until(due);
        host.run(frames);
        keys_.push_back({});
        for (const auto& atom : host.take_output(symbols::keys_out))
            if (atom.atom().size == 3)
                keys_.back().push_back(
                    {atom.frame, std::array<std::uint8_t, 3>{atom.bytes[sizeof(LV2_Atom)],
                                                             atom.bytes[sizeof(LV2_Atom) + 1],
                                                             atom.bytes[sizeof(LV2_Atom) + 2]}});
    }

    float out(const char* symbol) { return host.control(symbol); }
    /// The plugin's status and counters, to say why a cue was not struck.
    std::string counters() {
        std::ostringstream text;
        text << "status " << out(symbols::status) << ", connections " << out(symbols::connections)
             << ", lead " << out(symbols::lead) << " s, cues " << out(symbols::cues) << ", dropped "
             << out(symbols::cues_dropped) << ", late " << out(symbols::late_cues);
        for (const std::string& m : host.log_messages())
            text << "\n  log: " << m;
        return text.str();
    }
    bool status_is(float status) {
        return run_until([&] { return out(symbols::status) == status; });
    }

    /// A chord's note-ons on cue_in, one period from now; with `carried_ms`, after the lead as
    /// the accompanist stamps it (controllers 16 and 48, milliseconds).
    std::uint64_t cue(std::initializer_list<int> notes, std::optional<int> carried_ms = {}) {
        const std::uint64_t frame = host.clock() + period + 10;
        if (carried_ms) {
            const auto high = static_cast<std::uint8_t>(*carried_ms >> 7);
            const auto low = static_cast<std::uint8_t>(*carried_ms & 0x7F);
            host.queue_midi(symbols::cue_in, frame, std::array<std::uint8_t, 3>{0xB0, 16, high});
            host.queue_midi(symbols::cue_in, frame, std::array<std::uint8_t, 3>{0xB0, 48, low});
        }
        for (int note : notes) {
            const std::array<std::uint8_t, 3> on{0x90, static_cast<std::uint8_t>(note), 100};
            host.queue_midi(symbols::cue_in, frame, on);
        }
        return frame;
    }

    struct Key {
        std::uint64_t frame;
        std::array<std::uint8_t, 3> bytes;
    };
    std::vector<Key> keys() const {
        std::vector<Key> all;
        for (const auto& p : keys_)
            all.insert(all.end(), p.begin(), p.end());
        return all;
    }
    /// Runs until the hand has struck a whole chord (three pitch classes); the frame of its first
    /// note-on, none when it did not within run_until's 30 s.
    std::optional<std::uint64_t> first_strike() {
        if (!run_until([&] { return pitch_classes_struck().size() == 3; }))
            return std::nullopt;
        for (const Key& k : keys())
            if ((k.bytes[0] & 0xF0) == 0x90 && k.bytes[2] > 0)
                return k.frame;
        return std::nullopt;
    }
    std::set<int> pitch_classes_struck() const {
        std::set<int> pcs;
        for (const Key& k : keys())
            if ((k.bytes[0] & 0xF0) == 0x90 && k.bytes[2] > 0)
                pcs.insert(k.bytes[1] % 12);
        return pcs;
    }

    /// patch:Set of one of the address properties on cue_in.
    template <class Write>
    void patch_set(const char* property, Write write_value) {
        std::array<std::uint8_t, 512> buffer{};
        LV2_Atom_Forge forge;
        lv2_atom_forge_init(&forge, host.map_feature());
        lv2_atom_forge_set_buffer(&forge, buffer.data(), buffer.size());
        LV2_Atom_Forge_Frame frame;
        auto* object = reinterpret_cast<LV2_Atom*>(
            lv2_atom_forge_object(&forge, &frame, 0, host.map(LV2_PATCH__Set)));
        lv2_atom_forge_key(&forge, host.map(LV2_PATCH__property));
        lv2_atom_forge_urid(&forge, host.map(property));
        lv2_atom_forge_key(&forge, host.map(LV2_PATCH__value));
        write_value(forge);
        lv2_atom_forge_pop(&forge, &frame);
        const auto* body = reinterpret_cast<const std::uint8_t*>(object + 1);
        host.queue_atom(symbols::cue_in, host.clock(), object->type,
                        std::span<const std::uint8_t>(body, object->size));
    }

    Lv2TestHost host;

private:
    double slowdown_ = 1.0;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::vector<std::vector<Key>> keys_;
};

/// The arm as the plugin loads it (the bundled UR5, the default keyboard), for the emulated
/// controller the robot-mode tests connect to.
struct Ur5World {
    robot::RobotModel model =
        robot::RobotModel::from_file(source_dir() / "resources/robot/ur5.urdf");
    robot::Kinematics kinematics{model};
    robot::Keyboard keyboard{robot::KeyboardCalibration{}, kinematics};
    robot::Joints start = robot::chord_hover_pose(kinematics, keyboard, music::Chord::C, 0.015);

    std::unique_ptr<arm::test::LoopbackController> controller(std::uint16_t rtde_port = 0,
                                                              std::uint16_t script_port = 0) {
        return std::make_unique<arm::test::LoopbackController>(model, keyboard, start, rtde_port,
                                                               script_port);
    }
};

TEST(RobotPlugin, TheSimulatedArmStrikesEachCuedChordOnKeysOut) {
    RealTimeHost rt;
    ASSERT_TRUE(rt.status_is(statuses::running));
    const float lead = rt.out(symbols::lead);
    EXPECT_GT(lead, 0.5f);
    EXPECT_LT(lead, 2.0f);
    EXPECT_NE(rt.out("joint_2"), 0.0f); // the arm hovers over the keyboard
    rt.host.control(symbols::cue_lead) = lead + 0.2f;
    const std::uint64_t cued = rt.cue({65, 69, 72}); // F A C
    const std::optional<std::uint64_t> first = rt.first_strike();
    ASSERT_TRUE(first);
    EXPECT_EQ(rt.pitch_classes_struck(), (std::set<int>{5, 9, 0}));
    // Each note sounds about cue_lead after its cue, on the host's clock (loosely: the host's
    // periods and the arm's control thread are paced by the same wall clock, on a shared
    // machine).
    EXPECT_NEAR((static_cast<double>(*first) - static_cast<double>(cued)) / rate, lead + 0.2, 0.25);
    EXPECT_EQ(rt.out(symbols::cues), 1.0f);
    EXPECT_EQ(rt.out(symbols::late_cues), 0.0f);
    // Each note-on is released again.
    ASSERT_TRUE(rt.run_until([&] {
        int on = 0, off = 0;
        for (const auto& k : rt.keys())
            ((k.bytes[0] & 0xF0) == 0x90 ? on : off) += 1;
        return on == 3 && off == 3;
    }));
    EXPECT_EQ(rt.host.allocations(), 0u);
}

// In simulation the arm keeps the host's clock, not the wall clock: each period steps it. A host
// at half speed still hears each key when its cue said, in the host's frames, and none late.
TEST(RobotPlugin, TheSimulatedArmKeepsTheHostsClock) {
    RealTimeHost rt(2.0);
    ASSERT_TRUE(rt.status_is(statuses::running));
    const float lead = rt.out(symbols::lead);
    rt.host.control(symbols::cue_lead) = lead + 0.2f;
    const std::uint64_t cued = rt.cue({65, 69, 72}); // F A C
    const std::optional<std::uint64_t> first = rt.first_strike();
    ASSERT_TRUE(first) << rt.counters();
    // The planner aims the stroke at the cue's time; the simulated hand's contact is within a
    // fraction of a millisecond of it (the wall clock, at half speed, would halve the frames).
    EXPECT_NEAR((static_cast<double>(*first) - static_cast<double>(cued)) / rate, lead + 0.2,
                0.002);
    EXPECT_EQ(rt.out(symbols::late_keys), 0.0f);
    EXPECT_EQ(rt.host.allocations(), 0u);
}

// Cycles the host skipped (an xrun: the plugin was not run for them) passed on the host's clock;
// the host says so with time:Position, and the arm's clock moves on with it. A key still sounds
// when its cue said in the host's frames, not as many frames later as were skipped.
TEST(RobotPlugin, ASkippedCycleMovesTheSimulatedArmsClockOnWithTheHosts) {
    RealTimeHost rt;
    ASSERT_TRUE(rt.status_is(statuses::running));
    const float lead = rt.out(symbols::lead);
    rt.host.control(symbols::cue_lead) = lead + 0.2f;
    const std::uint64_t cued = rt.cue({65, 69, 72}); // F A C
    rt.run(period);
    rt.run(period);           // the cue is in
    rt.host.skip(8 * period); // 43 ms the plugin never ran, the hand on its way
    const std::optional<std::uint64_t> first = rt.first_strike();
    ASSERT_TRUE(first) << rt.counters();
    // Counting only the frames it ran, the arm would strike 8 periods (43 ms) late.
    EXPECT_NEAR((static_cast<double>(*first) - static_cast<double>(cued)) / rate, lead + 0.2,
                0.002);
    EXPECT_EQ(rt.host.allocations(), 0u);
}

// A retime on the cue stream (midi::cue_lead) moves the stroke it names: the hand, cued a lead
// ahead, strikes when the retime says, 60 ms later or 60 ms earlier, in the host's frames. The
// host runs at half speed, as above: at full speed on a loaded machine the arm's thread computed
// 3 keys too late for their period (late_keys), which says nothing of the retime.
TEST(RobotPlugin, ARetimeMovesTheStrokeItNames) {
    for (const double shift : {0.06, -0.06}) {
        RealTimeHost rt(2.0);
        ASSERT_TRUE(rt.status_is(statuses::running));
        const float lead = rt.out(symbols::lead);
        rt.host.control(symbols::cue_lead) = lead + 0.2f;
        const std::uint64_t cued = rt.cue({65, 69, 72}); // F A C: the hand moves from C
        const double due = static_cast<double>(cued) / rate + static_cast<double>(lead + 0.2f);
        const std::uint64_t at = cued + static_cast<std::uint64_t>(0.3 * rate);
        std::array<midi::MidiEvent, 4> retime{};
        ASSERT_EQ(midi::cue_lead::write_retime({due - static_cast<double>(at) / rate,
                                                due + shift - static_cast<double>(at) / rate},
                                               0, 0, retime),
                  4u);
        for (const midi::MidiEvent& e : retime)
            rt.host.queue_midi(symbols::cue_in, at,
                               std::array<std::uint8_t, 3>{e.bytes[0], e.bytes[1], e.bytes[2]});
        const std::optional<std::uint64_t> first = rt.first_strike();
        ASSERT_TRUE(first) << rt.counters();
        // Within the simulated contact's fraction of a millisecond and the retime's rounding to
        // whole milliseconds.
        EXPECT_NEAR(static_cast<double>(*first) / rate, due + shift, 0.0025) << "shift " << shift;
        EXPECT_EQ(rt.out(symbols::late_keys), 0.0f);
        EXPECT_EQ(rt.host.allocations(), 0u);
    }
}

// The accompanist's cues carry their lead: the arm strikes that long after the cue, whatever its
// own cue_lead control says (that is for streams without one), and a carried lead shorter than
// the arm needs is counted late.
TEST(RobotPlugin, ACueStreamsOwnLeadDecidesWhenItsChordSounds) {
    RealTimeHost rt;
    ASSERT_TRUE(rt.status_is(statuses::running));
    const float lead = rt.out(symbols::lead);
    rt.host.control(symbols::cue_lead) = 0.0f; // would make every stroke late
    const int carried = static_cast<int>(std::ceil(1000.0 * (lead + 0.3)));
    const std::uint64_t cued = rt.cue({67, 71, 74}, carried); // G B D
    const std::optional<std::uint64_t> first = rt.first_strike();
    ASSERT_TRUE(first);
    // Loosely, as above: the host's periods and the arm's thread share a loaded machine's clock.
    EXPECT_NEAR((static_cast<double>(*first) - static_cast<double>(cued)) / rate, carried / 1000.0,
                0.25);
    EXPECT_EQ(rt.out(symbols::late_cues), 0.0f);
    rt.run_for(1.0);
    rt.cue({60, 64, 67}, 100); // 0.1 s: far less than the arm needs
    rt.run_for(0.2);
    EXPECT_EQ(rt.out(symbols::late_cues), 1.0f);
}

TEST(RobotPlugin, RefusesCuesItCannotPlayAndCountsLateOnes) {
    RealTimeHost rt;
    ASSERT_TRUE(rt.status_is(statuses::running));
    rt.cue({61, 65, 68}); // C# F G#: no triad of C
    rt.run_for(0.2);
    EXPECT_EQ(rt.out(symbols::cues_dropped), 1.0f);
    rt.host.control(symbols::cue_lead) = 0.1f; // far less than the arm needs
    rt.cue({67, 71, 74});                      // G B D
    rt.run_for(0.2);
    EXPECT_EQ(rt.out(symbols::late_cues), 1.0f);
}

TEST(RobotPlugin, TheServoLookaheadChangesTheLeadItAsksFor) {
    RealTimeHost rt;
    ASSERT_TRUE(rt.status_is(statuses::running));
    const float lead = rt.out(symbols::lead);
    rt.host.control(symbols::lookahead) = 0.04f;
    ASSERT_TRUE(rt.run_until([&] {
        return rt.out(symbols::status) == statuses::running &&
               rt.out(symbols::lead) > lead + 0.005f;
    }));
}

TEST(RobotPlugin, TheEmergencyStopHoldsTheArmUntilReleased) {
    RealTimeHost rt;
    ASSERT_TRUE(rt.status_is(statuses::running));
    rt.host.control(symbols::emergency_stop) = 1.0f;
    ASSERT_TRUE(rt.status_is(statuses::emergency_stop));
    rt.host.control(symbols::cue_lead) = rt.out(symbols::lead) + 0.2f;
    rt.cue({60, 64, 67});
    rt.run_for(1.5);
    EXPECT_TRUE(rt.keys().empty()); // nothing is struck while stopped
    EXPECT_EQ(rt.out(symbols::cues_dropped), 1.0f);
    rt.host.control(symbols::emergency_stop) = 0.0f;
    ASSERT_TRUE(rt.status_is(statuses::running));
}

// An e-Series's 2 ms cycle is shorter than the instrumented control loop takes.
#if defined(__SANITIZE_ADDRESS__)
constexpr float kEmulatorRate = 125.0f;
#else
constexpr float kEmulatorRate = 500.0f;
#endif

TEST(RobotPlugin, TheEmulatorModeStrikesThroughRtdeAtTheControllersRate) {
    RealTimeHost rt;
    rt.host.control(symbols::mode) = robot_plugin::modes::emulator;
    rt.host.control(symbols::controller) = kEmulatorRate;
    ASSERT_TRUE(rt.run_until([&] {
        return rt.out(symbols::status) == statuses::running && rt.out(symbols::connections) == 1;
    }));
    // What is tested is striking through RTDE, not the timing (other tests hold strokes to their
    // time): a second of margin over the lead, so that a loaded machine stalling the control
    // thread or the emulator for a moment does not make the cue one that cannot be played.
    rt.host.control(symbols::cue_lead) = rt.out(symbols::lead) + 1.0f;
    rt.cue({62, 65, 69}); // D F A
    ASSERT_TRUE(rt.run_until([&] { return rt.pitch_classes_struck().size() == 3; }))
        << rt.counters();
    EXPECT_EQ(rt.pitch_classes_struck(), (std::set<int>{2, 5, 9}));
    bool said = false;
    for (const std::string& m : rt.host.log_messages())
        said = said || m.find("at " + std::to_string(static_cast<int>(kEmulatorRate)) + " Hz") !=
                           std::string::npos;
    EXPECT_TRUE(said);
}

TEST(RobotPlugin, ARobotAtAPatchedAddressIsReconnectedAfterItDiesAndSavedInState) {
    Ur5World world;
    auto controller = world.controller();
    const std::uint16_t rtde_port = controller->address().rtde_port;
    const std::uint16_t script_port = controller->address().script_port;
    RealTimeHost rt;
    rt.patch_set(robot_plugin::uris::host,
                 [](LV2_Atom_Forge& f) { lv2_atom_forge_string(&f, "127.0.0.1", 9); });
    rt.patch_set(robot_plugin::uris::rtdePort,
                 [&](LV2_Atom_Forge& f) { lv2_atom_forge_int(&f, rtde_port); });
    rt.patch_set(robot_plugin::uris::scriptPort,
                 [&](LV2_Atom_Forge& f) { lv2_atom_forge_int(&f, script_port); });
    rt.run_for(0.05);
    rt.host.control(symbols::mode) = robot_plugin::modes::robot;
    ASSERT_TRUE(rt.run_until([&] {
        return rt.out(symbols::status) == statuses::running && rt.out(symbols::connections) == 1;
    }));

    // The controller dies: the plugin goes on processing and says so, and cues are refused.
    controller->kill();
    ASSERT_TRUE(rt.status_is(statuses::reconnecting));
    rt.cue({60, 64, 67});
    EXPECT_TRUE(rt.run_until([&] { return rt.out(symbols::cues_dropped) >= 1.0f; }));
    // It comes back on the same ports: reconnected, and the arm plays.
    controller = world.controller(rtde_port, script_port);
    ASSERT_TRUE(rt.run_until([&] { return rt.out(symbols::connections) == 2; }));
    ASSERT_TRUE(rt.status_is(statuses::running));
    // What is tested is the reconnection, not the timing (other tests hold strokes to their
    // time): a second of margin over the lead, so that a loaded machine stalling the control
    // thread or the controller for a moment does not make the cue one that cannot be played.
    const float dropped_before = rt.out(symbols::cues_dropped);
    rt.host.control(symbols::cue_lead) = rt.out(symbols::lead) + 1.0f;
    rt.cue({64, 67, 71}); // E G B
    std::set<int> heard;
    ASSERT_TRUE(rt.run_until([&] {
        for (const robot::KeyEvent& e : controller->keys())
            if (e.on)
                heard.insert(e.note % 12);
        return heard.size() == 3;
    })) << rt.counters()
        << "\n(dropped before this cue: " << dropped_before << ")";
    EXPECT_EQ(heard, (std::set<int>{4, 7, 11}));

    // The address is in the plugin's state, and comes back with it.
    const std::string state = rt.host.save_state();
    EXPECT_THAT(state, HasSubstr(std::to_string(rtde_port)));
    RealTimeHost restored;
    restored.host.restore_state(state, true);
    restored.run_for(0.1); // the control thread takes the new address
    EXPECT_THAT(restored.host.save_state(), HasSubstr(std::to_string(rtde_port)));
}

} // namespace
} // namespace duet::test
