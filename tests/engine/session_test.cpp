// Sessions as files: what is written reads back equal, and a file that is corrupt, from a newer
// version, or has a field missing or mistyped is refused with a message naming the file and the
// problem.
#include "engine/session.hpp"
#include "support/paths.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::engine {
namespace {

Session example() {
    Session s;
    s.plugins.push_back({"http://duet-music.org/plugins/accompanist",
                         "Duet Accompanist",
                         {{"tempo", 96.5f}, {"lead", 0.125f}, {"octave", 3.0f}},
                         "@prefix a: <urn:x#> .\n<urn:duet:state> a:key \"C\" .\n"});
    s.plugins.push_back({"http://duet-music.org/plugins/robot",
                         "Duet Robot",
                         {{"mode", 2.0f}},
                         "<urn:duet:state> <urn:host> \"10.0.0.7\" .\n",
                         true});
    s.connections = {{"Duet Player:midi_out", "Duet Accompanist:melody_in"},
                     {"Duet Accompanist:chords_out", "system:playback_1"}};
    s.player = {true, "Duet Player", "melodies/ode.mid", 0.15, 6.0, 0.02, 42};
    s.synth = {true, "Duet Synth", "/usr/share/sounds/sf2/FluidR3_GM.sf2", false};
    s.robot.mode = "robot";
    s.keyboard = {true, "system:midi_capture_2"};
    return s;
}

class SessionFiles : public ::testing::Test {
protected:
    std::filesystem::path dir = test::binary_dir() / ("session-test-" + std::to_string(getpid()));
    void SetUp() override { std::filesystem::create_directories(dir); }
    void TearDown() override { std::filesystem::remove_all(dir); }

    std::filesystem::path write(const std::string& name, const std::string& text) {
        const auto path = dir / name;
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }
    /// The message load() gives for a file holding `text`.
    std::string refusal(const std::string& text) {
        const auto path = write("bad.duet.json", text);
        try {
            Session::load(path);
        } catch (const SessionError& e) {
            EXPECT_EQ(e.source(), path.string());
            EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": ", 0), 0u) << e.what();
            return e.problem();
        }
        ADD_FAILURE() << "the session was accepted: " << text;
        return {};
    }
    /// example() as JSON text with `from` replaced by `to` once.
    static std::string edited(const std::string& from, const std::string& to) {
        std::string text = example().dump();
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    }
};

TEST(Session, TextRoundTripsExactly) {
    const Session s = example();
    const Session back = Session::parse(s.dump(), "memory");
    EXPECT_EQ(back, s);
    EXPECT_EQ(back.plugins[0].controls.at("tempo"), 96.5f);
    EXPECT_EQ(back.player.seed, 42u);
}

TEST(Session, DefaultSessionRoundTrips) {
    EXPECT_EQ(Session::parse(Session{}.dump(), "memory"), Session{});
}

TEST(Session, WritesItsFormatAndVersion) {
    const std::string text = example().dump();
    EXPECT_NE(text.find("\"format\": \"duet-session\""), std::string::npos);
    EXPECT_NE(text.find("\"version\": 1"), std::string::npos);
}

TEST_F(SessionFiles, SaveThenLoadGivesTheSameSession) {
    const auto path = dir / "rehearsal.duet.json";
    example().save(path);
    EXPECT_EQ(Session::load(path), example());
}

TEST_F(SessionFiles, SaveReplacesTheFileAndLeavesNoTemporaryFile) {
    const auto path = dir / "rehearsal.duet.json";
    Session{}.save(path);
    example().save(path);
    EXPECT_EQ(Session::load(path), example());
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir))
        ++files;
    EXPECT_EQ(files, 1);
}

TEST_F(SessionFiles, SaveIntoAMissingFolderFailsAndNamesTheFile) {
    const auto path = dir / "no-such-folder" / "s.json";
    try {
        example().save(path);
        FAIL() << "saved into a missing folder";
    } catch (const SessionError& e) {
        EXPECT_EQ(e.source(), path.string());
    }
}

TEST_F(SessionFiles, AMissingFileIsNamed) {
    const auto path = dir / "absent.json";
    try {
        Session::load(path);
        FAIL();
    } catch (const SessionError& e) {
        EXPECT_EQ(e.source(), path.string());
        EXPECT_EQ(e.problem(), "cannot open the session file");
    }
}

TEST_F(SessionFiles, ACorruptFileIsRefused) {
    const std::string text = example().dump();
    EXPECT_EQ(refusal(text.substr(0, text.size() / 2)), "corrupt: not a JSON document");
    EXPECT_EQ(refusal(""), "corrupt: not a JSON document");
    EXPECT_EQ(refusal("[1, 2]"), "not a Duet session (the top level is an array, not an object)");
    EXPECT_EQ(refusal("{\"plugins\": []}"), "not a Duet session (no \"format\": \"duet-session\")");
}

TEST_F(SessionFiles, AFileFromANewerVersionIsRefused) {
    EXPECT_EQ(refusal(edited("\"version\": 1", "\"version\": 2")),
              "written by a newer Duet (session format version 2; this build reads up to "
              "version 1)");
    EXPECT_EQ(refusal(edited("\"version\": 1", "\"version\": \"1\"")),
              "version: missing or not a whole number");
}

TEST_F(SessionFiles, AMistypedFieldIsNamedWithWhatWasFound) {
    EXPECT_EQ(refusal(edited("\"tempo\": 96.5", "\"tempo\": \"fast\"")),
              "plugins[0].controls.tempo: expected a number, found a string");
    EXPECT_EQ(refusal(edited("\"seed\": 42", "\"seed\": true")),
              "player.seed: expected a number, found true/false");
    EXPECT_EQ(refusal(edited("\"auto_connect\": true", "\"auto_connect\": 1")),
              "keyboard.auto_connect: expected true or false, found a number");
    EXPECT_EQ(refusal(edited("\"connections\": [", "\"connections\": [3, ")),
              "connections[0]: expected an object, found a number");
    EXPECT_EQ(refusal(edited("\"drift\": 0.15", "\"drift\": 7")),
              "player.drift: out of range (0 to 0.5)");
    EXPECT_EQ(refusal(edited("\"mode\": \"robot\"", "\"mode\": \"arm\"")),
              "robot.mode: 'arm' is not simulation, emulator or robot");
    EXPECT_EQ(refusal(edited("\"source\": \"Duet Player:midi_out\"", "\"source\": \"midi_out\"")),
              "connections[0].source: 'midi_out' is not a full port name (client:port)");
}

TEST_F(SessionFiles, ABypassedPluginRoundTripsAndAnOlderFileHasNone) {
    const Session s = example();
    ASSERT_TRUE(s.plugins[1].bypassed);
    EXPECT_TRUE(Session::parse(s.dump(), "bypassed").plugins[1].bypassed);
    EXPECT_FALSE(Session::parse(s.dump(), "bypassed").plugins[0].bypassed);
    // Written before the field existed: not bypassed.
    nlohmann::json document = nlohmann::json::parse(s.dump());
    for (auto& plugin : document.at("plugins"))
        plugin.erase("bypassed");
    const std::string older = document.dump();
    ASSERT_EQ(older.find("bypassed"), std::string::npos) << older;
    const Session parsed = Session::parse(older, "older");
    EXPECT_FALSE(parsed.plugins[0].bypassed);
    EXPECT_FALSE(parsed.plugins[1].bypassed);
    EXPECT_EQ(refusal(edited("\"bypassed\": true", "\"bypassed\": 1")),
              "plugins[1].bypassed: expected true or false, found a number");
}

TEST_F(SessionFiles, APlayersSuddenChangeRoundTripsAndAnOlderFileHasNone) {
    Session s = example();
    s.player.accelerate_at_bar = 6.5;
    s.player.accelerate_by = -0.25;
    const Session back = Session::parse(s.dump(), "accelerating");
    EXPECT_EQ(back.player.accelerate_at_bar, 6.5);
    EXPECT_EQ(back.player.accelerate_by, -0.25);
    // Written before the fields existed: no sudden change.
    nlohmann::json document = nlohmann::json::parse(s.dump());
    document.at("player").erase("accelerate_at_bar");
    document.at("player").erase("accelerate_by");
    const Session parsed = Session::parse(document.dump(), "older");
    EXPECT_EQ(parsed.player.accelerate_at_bar, 0.0);
    EXPECT_EQ(parsed.player.accelerate_by, 0.0);
    EXPECT_EQ(parsed.player.seed, 42u);
    EXPECT_EQ(refusal(edited("\"accelerate_by\": 0.0", "\"accelerate_by\": 3")),
              "player.accelerate_by: out of range (-0.5 to 1)");
    EXPECT_EQ(refusal(edited("\"accelerate_at_bar\": 0.0", "\"accelerate_at_bar\": \"6\"")),
              "player.accelerate_at_bar: expected a number, found a string");
}

TEST_F(SessionFiles, AMissingFieldIsNamed) {
    EXPECT_EQ(refusal(edited("\"state\": \"<urn:duet:state>", "\"stat\": \"<urn:duet:state>")),
              "plugins[1].state: missing");
    EXPECT_EQ(refusal(edited("\"robot\": {", "\"robots\": {")), "robot: missing");
}

TEST_F(SessionFiles, TwoPluginsOfOneNameAreRefused) {
    EXPECT_EQ(refusal(edited("\"Duet Robot\"", "\"Duet Accompanist\"")),
              "plugins[1].name: 'Duet Accompanist' is already the name of plugins[0]");
}

TEST(RobotModes, NamesAndControlValuesCorrespond) {
    for (const char* mode : {"simulation", "emulator", "robot"})
        EXPECT_EQ(robot_mode_name(robot_mode_value(mode)), mode);
    EXPECT_EQ(robot_mode_value("robot"), 2.0f);
}

} // namespace
} // namespace duet::engine
