// duet-cli render and import-score, run as a user runs them.
#include "cli_runner.hpp"
#include "midi/midi_file.hpp"
#include "music/chord.hpp"
#include "support/paths.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace duet {
namespace {

using test::read_text;
using test::run_cli;

// RMS of the 16-bit samples of a canonical 44-byte-header WAV between two times.
double wav_rms(const std::filesystem::path& p, double from, double to) {
    std::ifstream in(p, std::ios::binary);
    std::vector<unsigned char> b{std::istreambuf_iterator<char>(in),
                                 std::istreambuf_iterator<char>()};
    const std::size_t rate = b[24] | b[25] << 8 | b[26] << 16;
    const std::size_t first = 44 + 4 * static_cast<std::size_t>(from * rate);
    const std::size_t last = std::min(b.size(), 44 + 4 * static_cast<std::size_t>(to * rate));
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = first; i + 1 < last; i += 2, ++count) {
        const auto s = static_cast<std::int16_t>(b[i] | b[i + 1] << 8);
        sum += (s / 32768.0) * (s / 32768.0);
    }
    return count ? std::sqrt(sum / count) : 0.0;
}

using json = nlohmann::json;

/// Renders `melody` (a bundled one) into a fresh `dir` with `options`; the take.json.
json render(const std::string& melody, const std::filesystem::path& dir,
            const std::string& options) {
    std::filesystem::remove_all(dir);
    const auto log = dir.parent_path() / (dir.filename().string() + ".log");
    std::filesystem::create_directories(dir.parent_path());
    EXPECT_EQ(run_cli("render '" + test::resource("melodies/" + melody).string() + "' -o '" +
                          dir.string() + "' " + options,
                      log),
              0)
        << read_text(log);
    return json::parse(read_text(dir / "take.json"), nullptr, false);
}

// Ode to Joy at 100 BPM: a bar is 2.4 s, the melody's first note at the take's 0.
constexpr double kOdeBar = 2.4;

// The paper's rule (--harmony bar) without the arm: the bar-line chord on every stroke, worked
// by hand, through the accompanist plugin.
TEST(RenderCommand, OdeToJoyGetsTheHandWorkedChordsAndAnAudibleWav) {
    const auto dir = test::binary_dir() / "render_test" / "ode";
    const json doc = render("ode_to_joy.mid", dir, "--model template --harmony bar --no-arm");
    ASSERT_FALSE(doc.is_discarded());

    const auto take = midi::read_file(dir / "take.mid");
    ASSERT_EQ(take.tracks.size(), 2u);
    const auto* chords = take.find_track("accompaniment");
    ASSERT_NE(chords, nullptr);
    // 16 bars of melody. Bars 2..17 get one chord each (every bar of Ode to Joy has τ <= 5, so
    // D = 1; bar 17 follows the last melody bar), bar 18 follows a silent bar and rests: 16
    // strokes of three notes.
    ASSERT_EQ(chords->notes.size(), 48u);
    // Worked by hand with the template (steps per pitch class, ties to the previous chord, then
    // C G F Am Dm Em Bdim):
    //   bar 1 E E F G  -> C 12, Em 12 -> C        (chord of bar 2)
    //   bar 2 G F E D  -> C, Dm, Em, G, Bdim 8; previous C -> C (bar 3)
    //   bar 3 C C D E  -> C 12, Am 12; previous C -> C (bar 4)
    //   bar 4 E. D D   -> G, Dm, Bdim 10 -> G (bar 5)
    const std::vector<std::vector<int>> expected = {
        {48, 52, 55}, {48, 52, 55}, {48, 52, 55}, {55, 59, 62}};
    for (std::size_t bar = 0; bar < expected.size(); ++bar) {
        for (std::size_t k = 0; k < 3; ++k) {
            const auto& n = chords->notes[bar * 3 + k];
            EXPECT_NEAR(n.on, kOdeBar * static_cast<double>(bar + 1), 1e-3) << "bar " << bar + 2;
            EXPECT_EQ(n.pitch, expected[bar][k]) << "bar " << bar + 2;
        }
    }
    // Sound during the melody's first bar and during the closing chord; the tail dies away.
    EXPECT_GT(wav_rms(dir / "take.wav", 0.2, 2.2), 0.01);
    EXPECT_GT(wav_rms(dir / "take.wav", 38.6, 40.0), 0.005);
    // The steady melody is matched exactly: every time gap is 0, by the analysis of the take and
    // by the meter.
    EXPECT_EQ(doc["partner"]["what"], "the chords");
    EXPECT_LT(std::abs(doc["analysis"]["mean_abs_time_gap"].get<double>()), 1e-3);
    EXPECT_EQ(doc["analysis"]["bars_measured"], 15);
    int measured = 0;
    for (const json& bar : doc["meter_bars"])
        if (bar["time_gap"].is_number()) {
            ++measured;
            EXPECT_LT(std::abs(bar["time_gap"].get<double>()), 1e-3) << bar.dump();
        }
    EXPECT_EQ(measured, 15);
    // Decided at the bar line: no arm, no lead.
    EXPECT_EQ(doc["accompanist_controls"]["lead"], 0.0);
    EXPECT_EQ(doc["accompanist_controls"]["anticipate"], 0.0);
    EXPECT_EQ(doc["accompanist_bars"].size(), 17u);
}

// The arm in the chain, as the demo: the accompanist anticipates by the lead the arm asks for,
// and the arm's keys land on the bar lines of the steady melody.
TEST(RenderCommand, WithTheArmItsKeysSoundOnTheBarLines) {
    const auto dir = test::binary_dir() / "render_test" / "ode_arm";
    const json doc = render("ode_to_joy.mid", dir, "--model template --harmony bar --no-wav");
    ASSERT_FALSE(doc.is_discarded());
    EXPECT_EQ(doc["partner"]["what"], "the arm's keys");
    EXPECT_EQ(doc["partner"]["port"], "Duet Robot:keys_out");
    EXPECT_EQ(doc["accompanist_controls"]["anticipate"], 1.0);
    const double lead = doc["accompanist_controls"]["lead"].get<double>();
    EXPECT_GT(lead, 0.9);
    EXPECT_LT(lead, 1.1);
    ASSERT_EQ(doc["strokes"].size(), 16u);
    for (std::size_t i = 0; i < doc["strokes"].size(); ++i) {
        const json& stroke = doc["strokes"][i];
        EXPECT_NEAR(stroke["time"].get<double>(), kOdeBar * static_cast<double>(i + 1), 0.005)
            << stroke.dump();
        EXPECT_EQ(stroke["keys"].size(), 3u) << stroke.dump();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "take.wav"));
}

// The default chain (listening, the shipped LSTM, the arm simulated), as the demo plays it. Bar 2
// (G F E D, written G) is chosen a second before it, from E E F: the model's likeliest is G, and
// Em, which shares two notes with C and with G, has the higher expected fit. A hedge must be
// credible: the bar's downbeat stroke is G and sounds under its G F, and Em, which once sounded
// under the first eight bars, sounds under none. (Its E D, which C and G fit alike, may be
// heard under either.)
TEST(RenderCommand, OdeToJoysSecondBarSoundsGThroughTheArm) {
    const auto dir = test::binary_dir() / "render_test" / "ode_default";
    const json doc = render("ode_to_joy.mid", dir, "--no-wav");
    ASSERT_FALSE(doc.is_discarded());
    EXPECT_EQ(doc["partner"]["what"], "the arm's keys");
    const auto chord_of = [](const json& stroke) {
        unsigned mask = 0;
        for (const json& key : stroke["keys"])
            mask |= 1U << (key.get<int>() % 12);
        return music::chord_from_pitch_class_mask(mask);
    };
    bool downbeat = false;
    for (const json& stroke : doc["strokes"]) {
        const double time = stroke["time"].get<double>();
        const auto chord = chord_of(stroke);
        ASSERT_TRUE(chord.has_value()) << stroke.dump();
        if (std::abs(time - kOdeBar) < 0.005) {
            EXPECT_EQ(*chord, music::Chord::G) << stroke.dump();
            downbeat = true;
        }
        if (time > kOdeBar + 0.005 && time < 1.5 * kOdeBar) {
            ADD_FAILURE() << "a stroke under bar 2's G F: " << stroke.dump();
        }
        if (time < 8 * kOdeBar) {
            EXPECT_NE(*chord, music::Chord::Em) << stroke.dump();
        }
    }
    EXPECT_TRUE(downbeat);
}

// The accompanist's flags set its controls by port symbol; the player's make the human.
TEST(RenderCommand, FlagsSetTheControlsAndThePlayer) {
    const auto steady = test::binary_dir() / "render_test" / "steady";
    const json plain = render("ode_to_joy.mid", steady, "--no-arm --no-wav");
    const auto dir = test::binary_dir() / "render_test" / "flags";
    const json doc = render("ode_to_joy.mid", dir,
                            "--no-arm --no-wav --key G --octave 4 --velocity 100 --strokes 2 "
                            "--model template --phrase-end 3 --tempo 96 --pickup auto "
                            "--accelerate-at 5 --accelerate-by 0.2");
    ASSERT_FALSE(doc.is_discarded());
    const json& controls = doc["accompanist_controls"];
    EXPECT_EQ(controls["key"], 7.0); // G major: its tonic
    EXPECT_EQ(controls["octave"], 4.0);
    EXPECT_EQ(controls["velocity"], 100.0);
    EXPECT_EQ(controls["strokes"], 2.0);
    EXPECT_EQ(controls["model"], 1.0);
    EXPECT_EQ(controls["phrase_end_bars"], 3.0);
    EXPECT_EQ(controls["tempo"], 96.0);
    EXPECT_EQ(controls["pickup"], -1.0);
    EXPECT_EQ(plain["accompanist_controls"]["tempo"], 100.0); // the melody's
    for (const json& bar : doc["accompanist_bars"]) {
        if (bar["played"].get<bool>()) {
            EXPECT_EQ(bar["strokes"], 2) << bar.dump();
        }
    }
    // 20 % faster from bar 5 (9.6 s of score) on: the last onset comes that much sooner.
    const auto last_onset = [](const std::filesystem::path& file) {
        const midi::Sequence take = midi::read_file(file); // kept while its track is read
        const auto* melody = take.find_track("melody");
        return melody && !melody->notes.empty() ? melody->notes.back().on : 0.0;
    };
    const double written = last_onset(steady / "take.mid");
    EXPECT_NEAR(last_onset(dir / "take.mid"), 4 * kOdeBar + (written - 4 * kOdeBar) / 1.2, 1e-3);
}

// The demo session (and a session file) takes the same flags: its accompanist's controls.
TEST(RenderCommand, TheDemoTakesTheFlagsToo) {
    const auto dir = test::binary_dir() / "render_test" / "demo";
    std::filesystem::remove_all(dir);
    const auto log = test::binary_dir() / "render_test" / "demo.log";
    ASSERT_EQ(
        run_cli("render --demo -o '" + dir.string() + "' --no-wav --model template --strokes 1",
                log),
        0)
        << read_text(log);
    const json doc = json::parse(read_text(dir / "take.json"), nullptr, false);
    ASSERT_FALSE(doc.is_discarded());
    EXPECT_EQ(doc["partner"]["what"], "the arm's keys");
    EXPECT_EQ(doc["accompanist_controls"]["model"], 1.0);
    EXPECT_EQ(doc["accompanist_controls"]["strokes"], 1.0);
    EXPECT_NE(doc["source"].get<std::string>().find("ode_to_joy"), std::string::npos);

    const auto missing = test::binary_dir() / "render_test" / "no-such-session.json";
    EXPECT_EQ(run_cli("render --session '" + missing.string() + "' -o '" + dir.string() + "'", log),
              1);
    EXPECT_NE(read_text(log).find("no-such-session.json"), std::string::npos) << read_text(log);
    EXPECT_EQ(run_cli("render --demo --session '" + missing.string() + "' -o x", log), 1);
    EXPECT_NE(read_text(log).find("--session or --demo, not both"), std::string::npos)
        << read_text(log);
}

TEST(RenderCommand, BrokenInputGivesAClearErrorAndNoOutput) {
    const auto dir = test::binary_dir() / "render_test_bad";
    std::filesystem::create_directories(dir);
    const auto bad = dir / "broken.mid";
    std::ofstream(bad, std::ios::binary) << "MThd\0\0";
    const auto log = dir / "log.txt";
    EXPECT_EQ(run_cli("render '" + bad.string() + "' -o '" + (dir / "take").string() + "'", log),
              1);
    EXPECT_NE(read_text(log).find("broken.mid"), std::string::npos) << read_text(log);
    EXPECT_FALSE(std::filesystem::exists(dir / "take" / "take.mid"));
    EXPECT_EQ(run_cli("render", log), 1);
    EXPECT_NE(read_text(log).find("usage"), std::string::npos) << read_text(log);
    EXPECT_EQ(run_cli("render x.mid -o y --tempo-drift", log), 1);
    EXPECT_NE(read_text(log).find("unknown option"), std::string::npos) << read_text(log);
    const std::string ode = "'" + test::resource("melodies/ode_to_joy.mid").string() + "' -o '" +
                            (dir / "take").string() + "' ";
    // A bad value is named with what it may be, before anything plays.
    const std::pair<const char*, const char*> refusals[] = {
        {"--strokes 3", "--strokes: paper, 1, 2, 4, not '3'"},
        {"--key H", "--key: 'H' is not a key"},
        {"--model big", "--model: lstm, template, not 'big'"},
        {"--octave 3.5", "--octave: a whole number"},
        {"--drift 2", "--drift"},
        {"--lead 0.5", "--lead is gone: the lead is the arm's"},
        {"--anticipate", "--anticipate is gone"},
        {"--model-file m.duetlstm", "--model-file is gone"},
    };
    for (const auto& [options, message] : refusals) {
        EXPECT_EQ(run_cli("render " + ode + options, log), 1) << options;
        EXPECT_NE(read_text(log).find(message), std::string::npos) << read_text(log);
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "take" / "take.mid"));
}

TEST(ImportScoreCommand, WritesTheMelodyAsMidi) {
    const auto dir = test::binary_dir() / "import_score_test";
    std::filesystem::create_directories(dir);
    const auto score = dir / "tune.txt";
    std::ofstream(score) << "title Tune\ntempo 120\nC4 2 G4 2 |\n";
    const auto log = dir / "log.txt";
    ASSERT_EQ(
        run_cli("import-score '" + score.string() + "' -o '" + (dir / "tune.mid").string() + "'",
                log),
        0)
        << read_text(log);
    const auto seq = midi::read_file(dir / "tune.mid");
    const auto* melody = seq.find_track("melody");
    ASSERT_NE(melody, nullptr);
    ASSERT_EQ(melody->notes.size(), 2u);
    EXPECT_EQ(melody->notes[1].pitch, 67);
    EXPECT_NEAR(melody->notes[1].on, 1.0, 1e-3); // two beats at 120 BPM
}

} // namespace
} // namespace duet
