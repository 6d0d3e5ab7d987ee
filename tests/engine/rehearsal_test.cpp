// The rehearsal engine on a private jackd with the project's plugins: the demo session makes
// chords on the synth's input and meter values; a session captured, saved, loaded into a fresh
// rehearsal and captured again is the same; a session that cannot open leaves nothing behind;
// the server going away is noticed.
#include "../plugins/clean_takes.hpp"
#include "engine/demo.hpp"
#include "engine/rehearsal.hpp"
#include "engine/take.hpp"
#include "engine_fixture.hpp"
#include "host/host_error.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include <unistd.h>

namespace duet::engine {
// Connections as "source -> destination" in failure messages.
void PrintTo(const Connection& c, std::ostream* out) {
    *out << c.source << " -> " << c.destination;
}
} // namespace duet::engine

namespace duet::engine::test {
namespace {

using duet::test::eventually;
using namespace std::chrono_literals;

class RehearsalTest : public EngineJackTest {
protected:
    ScratchDir scratch{"rehearsal-test"};
    const std::filesystem::path& dir = scratch.path;

    Session demo() const { return demo_session(melody(), suffix); }
};

TEST_F(RehearsalTest, OpensTheDemoWithItsClientsAndDefaultConnections) {
    Rehearsal rehearsal(demo(), options());
    ASSERT_NE(rehearsal.accompanist(), nullptr);
    ASSERT_NE(rehearsal.robot(), nullptr);
    ASSERT_NE(rehearsal.meter(), nullptr);
    ASSERT_NE(rehearsal.synth(), nullptr);
    ASSERT_NE(rehearsal.player(), nullptr);
    EXPECT_EQ(leftovers(), (std::set<std::string>{"Duet" + suffix, "Duet Accompanist" + suffix,
                                                  "Duet Robot" + suffix, "Duet Meter" + suffix,
                                                  "Duet Synth" + suffix, "Duet Player" + suffix}));
    const std::string acc = "Duet Accompanist" + suffix + ":";
    const std::string player = "Duet Player" + suffix + ":midi_out";
    // The arm is active in simulation: its keys are what sounds and what is measured, and the
    // chords go to neither (never doubled).
    const std::vector<Connection> expected = {
        {acc + "cue_out", "Duet Robot" + suffix + ":cue_in"},
        {player, acc + "melody_in"},
        {player, "Duet Meter" + suffix + ":human_in"},
        {"Duet Robot" + suffix + ":keys_out", "Duet Meter" + suffix + ":partner_in"},
        {"Duet Robot" + suffix + ":keys_out", "Duet Synth" + suffix + ":midi_in"},
        {"Duet Synth" + suffix + ":out_L", "system:playback_1"},
        {"Duet Synth" + suffix + ":out_R", "system:playback_2"}};
    EXPECT_TRUE(eventually([&] { return rehearsal.connections() == expected; }));
    EXPECT_EQ(rehearsal.connections(), expected);
    EXPECT_TRUE(rehearsal.warnings().empty());
    // The demo's settings reached the plugins.
    EXPECT_EQ(rehearsal.accompanist()->control("tempo"), 100.0f);
    EXPECT_EQ(rehearsal.meter()->control("tempo"), 100.0f);
    EXPECT_EQ(rehearsal.robot()->control("mode"), 0.0f); // simulation
    EXPECT_TRUE(rehearsal.server_alive());
}

TEST_F(RehearsalTest, TheDemoPlaysChordsIntoTheSynthAndTheMeterMeasures) {
    // The first chord's time holds to the frame only in a take without an xrun or a late key (a
    // skipped cycle moves the player's notes against the arm's keys): a take that had either
    // measures the machine's load, and the demo is opened and played again while the budget
    // lasts.
    const duet::test::CleanTakeBudget budget;
    std::string why;
    for (int played = 0; budget.another(played); ++played) {
        Rehearsal rehearsal(demo(), options());
        TakeRecorder recorder(rehearsal);
        ASSERT_TRUE(eventually([&] { return recorder.connected(); }));
        ASSERT_TRUE(eventually([&] {
            return rehearsal.accompanist()->pending_control_changes() == 0 &&
                   rehearsal.meter()->pending_control_changes() == 0;
        }));
        const std::size_t xruns = rehearsal.player()->client().xruns();
        const jack_nframes_t start = rehearsal.start_player(0.5);
        // Three bars measured: the chords of bars 2 to 4 met the melody's downbeats.
        ASSERT_TRUE(
            eventually([&] { return rehearsal.meter()->control("bars_measured") >= 3.0f; }, 60s));
        const RecordedTake take = recorder.take(start);
        const std::size_t more_xruns = rehearsal.player()->client().xruns() - xruns;
        const float late_keys = rehearsal.robot()
                                    ? rehearsal.robot()->control(plugins::robot::symbols::late_keys)
                                    : 0.0f;
        if (more_xruns > 0 || late_keys > 0.0f) {
            why += "take " + std::to_string(played + 1) + ": " + std::to_string(more_xruns) +
                   " xruns, " + std::to_string(static_cast<int>(late_keys)) + " late keys\n";
            continue;
        }
        RecordProperty("takes_played_again", played);
        EXPECT_GE(rehearsal.synth()->events(), 9u); // three triads struck, at least
        EXPECT_GT(rehearsal.synth()->audible_periods(), 0u);
        const auto meter = Rehearsal::outputs(*rehearsal.meter());
        const auto valid = static_cast<unsigned>(meter.at("valid"));
        EXPECT_TRUE(valid & 1u << 2) << "no synchronisation index";
        EXPECT_GT(meter.at("si"), 0.9f);
        EXPECT_LT(meter.at("mean_abs_tg"), 0.1f);

        ASSERT_GE(take.chords.size(), 9u);
        // The meter's own per-bar messages reached the take: as many bars measured as it counts.
        std::size_t measured = 0;
        for (const auto& bar : take.meter_bars)
            measured += bar.time_gap ? 1 : 0;
        EXPECT_GE(measured, 3u);
        EXPECT_EQ(static_cast<float>(measured), take.meter.at("bars_measured"));
        // The first chord sounds on bar 2's line: a bar (four beats at 100 BPM) after the first
        // note.
        EXPECT_NEAR(take.chords.front().on - take.melody.front().on, 2.4, 0.05);
        const TakeFiles files = write_take(take, dir);
        EXPECT_TRUE(std::filesystem::is_regular_file(files.midi));
        EXPECT_TRUE(std::filesystem::is_regular_file(files.json));
        return;
    }
    ADD_FAILURE() << "no take without an xrun or a late key within the budget:\n" << why;
}

TEST_F(RehearsalTest, ASessionCapturedSavedAndLoadedCapturesTheSame) {
    Session session = demo();
    session.plugins[0].controls["octave"] = 4.0f;
    session.plugins[0].controls["lead"] = 0.25f;
    // The robot's address lives in its state: give it one of its own.
    Session captured;
    {
        Rehearsal first(session, options());
        captured = first.capture();
    }
    auto& robot_state = captured.plugins[1].state;
    const auto at = robot_state.find("\"127.0.0.1\"");
    ASSERT_NE(at, std::string::npos) << robot_state;
    robot_state.replace(at, 11, "\"10.1.2.3\"");
    captured.connections.push_back(
        {"Duet Player" + suffix + ":midi_out", "Duet Synth" + suffix + ":midi_in"});
    std::sort(captured.connections.begin(), captured.connections.end());

    Session again;
    {
        Rehearsal second(captured, options());
        EXPECT_TRUE(eventually([&] { return second.connections() == captured.connections; }));
        again = second.capture();
    }
    EXPECT_EQ(again.plugins, captured.plugins);
    EXPECT_EQ(again.connections, captured.connections);
    EXPECT_EQ(again, captured);
    EXPECT_NE(again.plugins[1].state.find("\"10.1.2.3\""), std::string::npos);
    EXPECT_EQ(again.plugins[0].controls.at("octave"), 4.0f);

    const auto file = dir / "session.json";
    again.save(file);
    const Session loaded = Session::load(file);
    EXPECT_EQ(loaded, again);
    Rehearsal third(loaded, options());
    EXPECT_TRUE(eventually([&] { return third.connections() == loaded.connections; }));
    EXPECT_EQ(third.capture(), loaded);
}

TEST_F(RehearsalTest, APluginThatIsNotInstalledOpensNothing) {
    Session session = demo();
    session.plugins.push_back({"http://example.org/not-installed", "Missing" + suffix, {}, {}});
    EXPECT_THROW(Rehearsal(session, options()), host::PluginNotFound);
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

TEST_F(RehearsalTest, AControlThePluginLacksOpensNothing) {
    Session session = demo();
    session.plugins[2].controls["no_such_control"] = 1.0f;
    try {
        Rehearsal rehearsal(session, options());
        FAIL() << "opened";
    } catch (const host::HostError& e) {
        EXPECT_NE(std::string(e.what()).find("control 'no_such_control'"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

TEST_F(RehearsalTest, AStateOfAnotherPluginOpensNothing) {
    Session captured;
    {
        Rehearsal first(demo(), options());
        captured = first.capture();
    }
    ASSERT_TRUE(eventually([&] { return leftovers().empty(); }));
    std::swap(captured.plugins[0].state, captured.plugins[2].state);
    EXPECT_THROW(Rehearsal(captured, options()), host::StateError);
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

TEST_F(RehearsalTest, AMissingMelodyOpensNothing) {
    Session session = demo();
    session.player.melody = (dir / "absent.mid").string();
    EXPECT_ANY_THROW(Rehearsal(session, options()));
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

TEST_F(RehearsalTest, AConnectionToAPortThatIsNotThereIsReportedAndSkipped) {
    Session session = demo();
    session.keyboard.auto_connect = true;
    session.keyboard.port = "Keyboard:capture";
    std::vector<std::string> said;
    auto o = options();
    o.say = [&](const std::string& line) { said.push_back(line); };
    Rehearsal rehearsal(session, o);
    // Both of the keyboard's connections: to the accompanist and to the meter.
    ASSERT_EQ(rehearsal.warnings().size(), 2u);
    EXPECT_EQ(rehearsal.warnings()[0].rfind(
                  "Keyboard:capture -> Duet Accompanist" + suffix + ":melody_in: ", 0),
              0u)
        << rehearsal.warnings()[0];
    EXPECT_EQ(
        rehearsal.warnings()[1].rfind("Keyboard:capture -> Duet Meter" + suffix + ":human_in: ", 0),
        0u)
        << rehearsal.warnings()[1];
}

TEST_F(RehearsalTest, AutoConnectPatchesTheFirstHardwareMidiInput) {
    // The dummy backend has no MIDI ports: a client stands in for the keyboard's port (not
    // physical), named explicitly.
    struct Idle final : jack::ProcessHandler {
        void process(jack_nframes_t) noexcept override {}
    } idle;
    jack::Client keyboard{server.client_name("keyboard"), server.name()};
    const jack::Port capture = keyboard.register_midi_output("capture");
    keyboard.activate(idle); // JACK connects only ports of active clients
    Session session = demo();
    session.keyboard = {true, capture.name()};
    Rehearsal rehearsal(session, options());
    EXPECT_TRUE(eventually([&] {
        return observer.connected(capture.name(), "Duet Accompanist" + suffix + ":melody_in");
    }));
    EXPECT_TRUE(eventually(
        [&] { return observer.connected(capture.name(), "Duet Meter" + suffix + ":human_in"); }));
    EXPECT_TRUE(rehearsal.warnings().empty());
}

TEST_F(RehearsalTest, NoticesTheServerGoingAway) {
    Rehearsal rehearsal(demo(), options());
    EXPECT_TRUE(rehearsal.server_alive());
    server.stop();
    EXPECT_TRUE(eventually([&] { return !rehearsal.server_alive(); }));
    EXPECT_FALSE(rehearsal.server_problem().empty());
}

} // namespace
} // namespace duet::engine::test
