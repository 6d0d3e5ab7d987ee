// `duet --headless`: the demo plays its melody to the end and writes the take; session files that
// are corrupt, from a newer version or mistyped are refused with a clear message and leave no
// JACK client behind.
#include "duet_run.hpp"
#include "engine/session.hpp"
#include "engine_fixture.hpp"
#include "midi/midi_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace duet::engine::test {
namespace {

class Headless : public EngineJackTest {
protected:
    ScratchDir scratch{"headless-test"};
    const std::filesystem::path& dir = scratch.path;

    std::string on_server() const {
        return "--server " + server.name() + " --no-start-server --name-suffix " + suffix;
    }
};

TEST_F(Headless, TheDemoPlaysTheMelodyToItsEndAndWritesTheTake) {
    const auto take = dir / "take";
    const DuetRun run = run_duet("--headless --demo --melody " + quoted(melody()) + " --take " +
                                 quoted(take) + " " + on_server());
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("JACK: joined the running JACK server '" + server.name() + "'"),
              std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("wrote " + (take / "take.mid").string()), std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("wrote " + (take / "take.json").string()), std::string::npos);
    EXPECT_NE(run.output.find("wrote " + (take / "take.wav").string()), std::string::npos);
    EXPECT_GT(std::filesystem::file_size(take / "take.wav"), 44u + 48000u * 2u * 4u);

    // The whole melody was played and recorded, with the chords.
    const midi::Sequence written = midi::read_file(melody());
    const midi::Sequence recorded = midi::read_file(take / "take.mid");
    ASSERT_EQ(recorded.tracks.size(), 2u);
    EXPECT_EQ(recorded.tracks[0].name, "Melody");
    EXPECT_EQ(recorded.tracks[0].notes.size(), written.tracks.front().notes.size());
    EXPECT_EQ(recorded.tracks[1].name, "Accompaniment");
    EXPECT_GE(recorded.tracks[1].notes.size(), 3u * 3u);

    std::ifstream in(take / "take.json");
    const auto doc = nlohmann::json::parse(in);
    EXPECT_EQ(doc.at("melody_notes"), written.tracks.front().notes.size());
    EXPECT_GE(doc.at("strokes").size(), 3u);
    EXPECT_GE(doc.at("meter").at("bars_measured").get<double>(), 3.0);
    EXPECT_GT(doc.at("meter").at("si").get<double>(), 0.9);
    EXPECT_GE(doc.at("analysis").at("bars_measured").get<int>(), 3);
    EXPECT_EQ(doc.at("events_lost"), 0);
    // Nothing is left on the server.
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

// --loop: the melody again in tempo, a bar's rest after its last bar; once the seconds are up no
// playback begins, and the one playing goes to its end and its last chord, so nothing is left
// sounding.
TEST_F(Headless, TheLoopPlaysTheMelodyAgainAndEndsWithAWholePlayback) {
    // Two bars of quarter notes at 120 BPM: 4 s a playback, then a bar's rest (2 s).
    midi::Sequence written;
    written.tempo_map = {{0.0, 120.0}};
    written.tracks.push_back({"Melody", {}, 0});
    const int pitches[] = {60, 62, 64, 65, 67, 65, 64, 62};
    for (int i = 0; i < 8; ++i)
        written.tracks[0].notes.push_back(
            {static_cast<std::uint8_t>(pitches[i]), 90, 0.5 * i, 0.5 * i + 0.45, 0});
    const auto tune = dir / "two_bars.mid";
    midi::write_file(tune, written, 120.0);
    const auto& notes = written.tracks.front().notes;
    // Up in the second playback (begun at about 6.5 s, over at about 10.5 s).
    const double seconds = 8.0;
    const auto take = dir / "loop";
    const DuetRun run =
        run_duet("--headless --demo --loop --melody " + quoted(tune) + " --seconds " +
                 std::to_string(seconds) + " --take " + quoted(take) + " " + on_server());
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("player: 2 playbacks of 2 bars, 4 bars played, 0 late events, "
                              "0 dropped"),
              std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find(" chord notes, 0 still sounding at the end"), std::string::npos)
        << run.output;

    const midi::Sequence recorded = midi::read_file(take / "take.mid");
    ASSERT_EQ(recorded.tracks.size(), 2u);
    ASSERT_EQ(recorded.tracks[0].notes.size(), 2 * notes.size());
    // The second playback is the first one again, in tempo: every note of it comes the melody's
    // two bars and the bar's rest after the same note of the first one, 6 s at the written tempo
    // (on the bar line the meter counts, whatever the demo's player drifts), whatever the run's
    // polling (50 ms); within one tick of the take's MIDI file (0.52 ms at 120 BPM).
    const auto& played = recorded.tracks[0].notes;
    std::vector<double> gaps;
    for (std::size_t i = 0; i < notes.size(); ++i) {
        ASSERT_EQ(played[notes.size() + i].pitch, played[i].pitch);
        gaps.push_back(played[notes.size() + i].on - played[i].on);
    }
    const auto [shortest, longest] = std::minmax_element(gaps.begin(), gaps.end());
    EXPECT_NEAR(*shortest, 6.0, 0.0015);
    EXPECT_NEAR(*longest, 6.0, 0.0015);
    EXPECT_FALSE(recorded.tracks[1].notes.empty());
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

TEST_F(Headless, BadSessionFilesAreRefusedClearlyAndOpenNothing) {
    std::string valid = Session{}.dump();
    const auto replace = [&](const std::string& from, const std::string& to) {
        std::string text = valid;
        return text.replace(text.find(from), from.size(), to);
    };
    const struct {
        const char* name;
        std::string text;
        std::string problem;
    } cases[] = {
        {"corrupt.json", valid.substr(0, valid.size() / 2), "corrupt: not a JSON document"},
        {"newer.json", replace("\"version\": 1", "\"version\": 7"),
         "written by a newer Duet (session format version 7; this build reads up to version 1)"},
        {"mistyped.json", replace("\"mode\": \"simulation\"", "\"mode\": 0"),
         "robot.mode: expected a string, found a number"},
    };
    for (const auto& c : cases) {
        const auto file = dir / c.name;
        std::ofstream(file) << c.text;
        const DuetRun run = run_duet("--headless --session " + quoted(file) + " " + on_server());
        EXPECT_EQ(run.status, 1) << run.output;
        EXPECT_EQ(run.output, "duet: " + file.string() + ": " + c.problem + "\n");
        EXPECT_EQ(leftovers(), std::set<std::string>{});
    }
}

TEST_F(Headless, ASavedSessionRunsHeadlessForTheSecondsAsked) {
    const auto file = dir / "session.json";
    const DuetRun demo =
        run_duet("--headless --demo --melody " + quoted(melody()) + " --take " + quoted(dir / "t") +
                 " --seconds 1 --save-session " + quoted(file) + " " + on_server());
    ASSERT_EQ(demo.status, 0) << demo.output;
    const Session saved = Session::load(file);
    EXPECT_EQ(saved.plugins.size(), 3u);
    EXPECT_EQ(saved.connections.size(), 7u);

    const DuetRun run =
        run_duet("--headless --session " + quoted(file) + " --seconds 1 " + on_server());
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("plugin: Duet Meter" + suffix), std::string::npos) << run.output;
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

} // namespace
} // namespace duet::engine::test
