// duet-cli render and import-score, run as a user runs them.
#include "cli_runner.hpp"
#include "midi/midi_file.hpp"
#include "support/paths.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>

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

// The paper's rule (--harmony bar): the bar-line chord on every stroke, worked by hand.
TEST(RenderCommand, OdeToJoyGetsTheHandWorkedChordsAndAnAudibleWav) {
    const auto out = test::binary_dir() / "render_test" / "ode";
    std::filesystem::remove_all(out.parent_path());
    const auto log = test::binary_dir() / "render_test.log";
    ASSERT_EQ(run_cli("render '" + test::resource("melodies/ode_to_joy.mid").string() + "' -o '" +
                          out.string() + "' --model template --harmony bar",
                      log),
              0)
        << read_text(log);

    const auto take = midi::read_file(out.string() + ".mid");
    ASSERT_EQ(take.tracks.size(), 2u);
    const auto* chords = take.find_track("accompaniment");
    ASSERT_NE(chords, nullptr);
    // 16 bars of melody at 100 BPM (a bar is 2.4 s) from t = 0.5 s. Bars 2..17 get one chord each
    // (every bar of Ode to Joy has τ <= 5, so D = 1; bar 17 follows the last melody bar), bar 18
    // follows a silent bar and rests: 16 strokes of three notes.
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
            EXPECT_NEAR(n.on, 0.5 + 2.4 * static_cast<double>(bar + 1), 1e-3) << "bar " << bar + 2;
            EXPECT_EQ(n.pitch, expected[bar][k]) << "bar " << bar + 2;
        }
    }
    // Sound during the melody's first bar and during the closing chord; the tail dies away.
    EXPECT_GT(wav_rms(out.string() + ".wav", 0.7, 2.7), 0.01);
    EXPECT_GT(wav_rms(out.string() + ".wav", 39.1, 40.5), 0.005);
    EXPECT_NE(read_text(log).find("wrote"), std::string::npos);
    // The steady melody is matched exactly: every time gap is 0 (to rounding, printed as e-12).
    const std::string json = read_text(out.string() + ".json");
    const auto gap = json.find("\"mean_abs_time_gap\": ");
    ASSERT_NE(gap, std::string::npos) << json.substr(0, 2000);
    EXPECT_LT(std::abs(std::stod(json.substr(gap + 21, 30))), 1e-6);
    EXPECT_NE(json.find("\"bars_measured\": 15"), std::string::npos);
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
    EXPECT_FALSE(std::filesystem::exists(dir / "take.mid"));
    EXPECT_EQ(run_cli("render", log), 1);
    EXPECT_NE(read_text(log).find("usage"), std::string::npos) << read_text(log);
    EXPECT_EQ(run_cli("render x.mid -o y --tempo-drift", log), 1);
    EXPECT_NE(read_text(log).find("unknown option"), std::string::npos) << read_text(log);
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
