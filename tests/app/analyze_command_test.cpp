// duet-cli analyze, run as a user runs it: numbers, analysis.json and the PNG plots.
#include "cli_runner.hpp"
#include "support/paths.hpp"

#ifdef DUET_HAVE_PLOTS
#include "plots/piano_roll_plot.hpp"
#include "plots/plot_style.hpp"

#include <QColor>
#include <QImage>
#include <QString>
#endif

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include <gtest/gtest.h>

namespace duet {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::run_cli;

nlohmann::json read_json(const fs::path& path) {
    return nlohmann::json::parse(read_text(path), nullptr, false);
}

std::string quoted(const fs::path& path) {
    return "'" + path.string() + "'";
}

#ifdef DUET_HAVE_PLOTS
/// Pixels within `tolerance` of `colour` in every channel.
int count_colour(const QImage& image, const QColor& colour, int tolerance) {
    int count = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            if (std::abs(c.red() - colour.red()) <= tolerance &&
                std::abs(c.green() - colour.green()) <= tolerance &&
                std::abs(c.blue() - colour.blue()) <= tolerance)
                ++count;
        }
    return count;
}

QImage load(const fs::path& path) {
    return QImage(QString::fromStdString(path.string()));
}
#endif

/// Renders Ode to Joy (melody and the accompanist's chords, no arm, no WAV) into `dir`; returns
/// the take.
fs::path rendered_take(const fs::path& dir) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto log = dir / "render.log";
    EXPECT_EQ(run_cli("render " + quoted(test::resource("melodies/ode_to_joy.mid")) + " -o " +
                          quoted(dir / "ode") + " --no-wav --no-arm",
                      log),
              0)
        << read_text(log);
    return dir / "ode" / "take.mid";
}

TEST(AnalyzeCommand, RenderedTakeGetsNumbersAndFourPlots) {
    const auto dir = test::binary_dir() / "analyze_test" / "rendered";
    const auto take = rendered_take(dir);
    const auto out = dir / "analysis";
    const auto log = dir / "analyze.log";
    ASSERT_EQ(run_cli("analyze " + quoted(take) + " -o " + quoted(out) +
                          " --plot-width 800 --plot-height 450",
                      log),
              0)
        << read_text(log);
    const std::string printed = read_text(log);
    const auto analysis = read_json(out / "analysis.json");
    ASSERT_FALSE(analysis.is_discarded()) << "analysis.json does not parse";
    // The render plays every chord on the bar line with the melody's downbeat: 17 bars (16 of
    // melody and the closing chord), bar 1 has no chord yet, bar 17 no melody; TG is 0.
    EXPECT_EQ(analysis["summary"]["bars"], 17);
    EXPECT_EQ(analysis["summary"]["bars_measured"], 15);
    EXPECT_NEAR(analysis["summary"]["mean_abs_time_gap"].get<double>(), 0.0, 1e-3);

    const auto& plots = analysis["plots"];
#ifdef DUET_HAVE_PLOTS
    ASSERT_EQ(plots["written"], true) << plots.dump();
    EXPECT_EQ(plots["width"], 800);
    EXPECT_EQ(plots["height"], 450);
    ASSERT_EQ(plots["files"].size(), 4u);
    for (const char* name : {"piano_roll", "time_gaps", "deviations", "sae"}) {
        const fs::path file = plots["files"][name].get<std::string>();
        EXPECT_EQ(file, out / (std::string(name) + ".png"));
        EXPECT_NE(printed.find("wrote " + file.string()), std::string::npos) << name;
        const QImage image = load(file);
        ASSERT_FALSE(image.isNull()) << file;
        EXPECT_EQ(image.width(), 800) << name;
        EXPECT_EQ(image.height(), 450) << name;
    }
    // Not blank: the series are drawn in their colours. The accompaniment's chords (velocity
    // 80, the render's default) fill whole bars; the time-gap markers, the (flat) box and the
    // (flat) SAE line are drawn in the series colour, well beyond its legend marker alone.
    const QColor chords = ui::velocity_colour(metrics::Voice::partner, 80);
    EXPECT_GT(count_colour(load(out / "piano_roll.png"), chords, 0), 5000);
    EXPECT_GT(count_colour(load(out / "time_gaps.png"), ui::kSeriesColour, 10), 400);
    EXPECT_GT(count_colour(load(out / "deviations.png"), ui::kSeriesColour, 40), 400);
    EXPECT_GT(count_colour(load(out / "sae.png"), ui::kSeriesColour, 40), 800);
#else
    EXPECT_EQ(plots["written"], false);
    EXPECT_NE(printed.find("no plots: plots are not available"), std::string::npos) << printed;
    EXPECT_FALSE(fs::exists(out / "piano_roll.png"));
#endif
}

// The bundled melody alone: no partner track. Refused, naming what is missing, and no crash.
TEST(AnalyzeCommand, OneTrackTakeIsRefusedWithTheReason) {
    const auto dir = test::binary_dir() / "analyze_test" / "one_track";
    fs::remove_all(dir);
    const auto log = test::binary_dir() / "analyze_test" / "one_track.log";
    fs::create_directories(log.parent_path());
    const int status = run_cli(
        "analyze " + quoted(test::resource("melodies/ode_to_joy.mid")) + " -o " + quoted(dir), log);
    EXPECT_EQ(status, 1) << read_text(log);
    EXPECT_NE(read_text(log).find("for the partner voice"), std::string::npos) << read_text(log);
}

// The same melody split at a key below every note: the partner voice is empty. Every metric
// that needs it is reported with the reason, and the plots are still written.
TEST(AnalyzeCommand, OneVoiceTakeReportsAndStillPlots) {
    const auto out = test::binary_dir() / "analyze_test" / "one_voice";
    fs::remove_all(out);
    const auto log = test::binary_dir() / "analyze_test" / "one_voice.log";
    ASSERT_EQ(run_cli("analyze " + quoted(test::resource("melodies/ode_to_joy.mid")) +
                          " --split-key 30 -o " + quoted(out),
                      log),
              0)
        << read_text(log);
    const std::string printed = read_text(log);
    EXPECT_NE(printed.find("the partner voice has no notes"), std::string::npos) << printed;
    const auto analysis = read_json(out / "analysis.json");
    ASSERT_FALSE(analysis.is_discarded());
    EXPECT_EQ(analysis["summary"]["bars_measured"], 0);
    EXPECT_TRUE(analysis["summary"]["mae"].is_null());
    EXPECT_EQ(analysis["summary"]["reasons"]["mae"], "no_partner_keystrokes");
#ifdef DUET_HAVE_PLOTS
    ASSERT_EQ(analysis["plots"]["written"], true);
    for (const char* name : {"piano_roll", "time_gaps", "deviations", "sae"}) {
        const QImage image = load(out / (std::string(name) + ".png"));
        EXPECT_EQ(image.size(), QSize(900, 500)) << name;
    }
#endif
}

TEST(AnalyzeCommand, NoPlotsFlagWritesNone) {
    const auto dir = test::binary_dir() / "analyze_test" / "no_plots";
    const auto take = rendered_take(dir);
    const auto out = dir / "analysis";
    const auto log = dir / "analyze.log";
    ASSERT_EQ(run_cli("analyze " + quoted(take) + " -o " + quoted(out) + " --no-plots", log), 0)
        << read_text(log);
    const auto analysis = read_json(out / "analysis.json");
    EXPECT_EQ(analysis["plots"]["written"], false);
    EXPECT_FALSE(analysis["plots"]["reason"].get<std::string>().empty());
    EXPECT_FALSE(fs::exists(out / "sae.png"));
}

} // namespace
} // namespace duet
