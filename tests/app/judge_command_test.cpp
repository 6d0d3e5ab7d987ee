// duet-cli judge, run as a user runs it, on a small part of POP909: the table's rows, and the
// order a musician expects of them.
#include "accompany/harmony_model.hpp"
#include "cli_runner.hpp"
#include "data/pop909.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet {
namespace {

using test::read_text;
using test::run_cli;

TEST(JudgeCommand, WithoutTheDataSetSaysWhatIsMissing) {
    const auto log = test::binary_dir() / "judge_usage.log";
    EXPECT_NE(run_cli("judge -o report.md", log), 0);
    EXPECT_NE(read_text(log).find("--pop909"), std::string::npos);
}

// Songs 1..120 split by song; the first 4 of their test part, through the real engine.
TEST(JudgeCommand, ScoresTheEngineBesideTheReferencesOnHeldOutSongs) {
    const auto root = test::pop909_dir();
    if (root.empty() || data::pop909_songs_folder(root).empty())
        GTEST_SKIP() << "POP909 not found (set DUET_POP909_DIR); skipping the judge";
    const auto dir = test::binary_dir() / "judge_report";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    // A model report with a title and an older judge block: the block is replaced, the rest kept.
    {
        std::ofstream summary(dir / "model-report.md");
        summary << "# Chord model report\n\n<!-- judge: begin -->\nold\n<!-- judge: end -->\n"
                   "\n## Data\n";
    }
    const auto log = dir / "judge.log";
    ASSERT_EQ(run_cli("judge --pop909 '" + root.string() +
                          "' --songs 120 --limit 4 --robot-lead "
                          "0.3 --json '" +
                          (dir / "judge.json").string() + "' --summary-into '" +
                          (dir / "model-report.md").string() + "' -o '" +
                          (dir / "harmony-report.md").string() + "'",
                      log),
              0)
        << read_text(log);
    const auto j = nlohmann::json::parse(read_text(dir / "judge.json"));
    EXPECT_EQ(j["songs"], 4);
    EXPECT_GT(j["bars"].get<int>(), 100);
    std::map<std::string, nlohmann::json> fit;
    for (const auto& row : j["rows"])
        fit[row["name"].get<std::string>()] = row["fit"];
    ASSERT_EQ(fit.size(), 16u);
    const auto nic = [&](const std::string& name) {
        EXPECT_TRUE(fit.count(name)) << name;
        return fit[name]["note_in_chord"].get<double>();
    };
    const double listening = nic("Duet, listening (the default session)");
    const double bar_chord = nic("Duet, the paper's bar chord");
    const double tonic = nic("always the tonic");
    const double labels = nic("annotated chords (ceiling)");
    const double template_previous = nic("template on the previous bar");
    // The annotated chords fit far better than a guess from the bar before; listening beats the
    // paper's one chord a bar, and is not below the tonic.
    EXPECT_GT(labels, template_previous + 0.05);
    EXPECT_GT(listening, bar_chord + 0.03);
    EXPECT_GT(listening, tonic);
    // The HMM hearing the whole phrase is a ceiling, not a causal rival (on 4 songs it need not
    // beat the filter's strict accuracy; over the test part it does, 39.7 % against 33.5 %).
    for (const auto& row : j["rows"]) {
        if (row["name"] == "HMM smoother (sees the future)") {
            EXPECT_EQ(row["kind"], "reference (sees the future)");
        }
    }
    EXPECT_TRUE(fit.count("HMM smoother (sees the future)"));
    for (const auto& [name, f] : fit) {
        EXPECT_GE(f["note_in_chord"].get<double>(), 0.0) << name;
        EXPECT_LE(f["note_in_chord"].get<double>(), 1.0) << name;
        EXPECT_GT(f["coverage"].get<double>(), 0.8) << name;
    }
    const std::string summary = read_text(dir / "model-report.md");
    EXPECT_EQ(summary.find("old"), std::string::npos);
    EXPECT_EQ(summary.rfind("# Chord model report\n", 0), 0u);
    EXPECT_NE(summary.find("## What sounds under the melody"), std::string::npos);
    EXPECT_NE(summary.find("## Data"), std::string::npos);
    const std::string report = read_text(dir / "harmony-report.md");
    EXPECT_NE(report.find("CTnCTR = (n_c + n_p) / (n_c + n_n)"), std::string::npos);
    EXPECT_NE(report.find("duet-cli judge --pop909"), std::string::npos);
}

// The listening chooser's harmony model is what the training songs' labels say: learnt again
// from POP909, it matches the shipped constants to their six significant digits.
TEST(JudgeCommand, TheShippedHarmonyModelIsLearntFromTheTrainingSongs) {
    const auto root = test::pop909_dir();
    if (root.empty() || data::pop909_songs_folder(root).empty())
        GTEST_SKIP() << "POP909 not found (set DUET_POP909_DIR); skipping the harmony model";
    const auto log = test::binary_dir() / "judge_harmony_model.log";
    ASSERT_EQ(run_cli("judge --pop909 '" + root.string() + "' --harmony-model", log), 0)
        << read_text(log);
    const std::string text = read_text(log);
    std::vector<double> printed;
    for (const char* p = text.c_str(); *p != '\0';) {
        if (*p >= '0' && *p <= '9') {
            char* end = nullptr;
            printed.push_back(std::strtod(p, &end));
            p = end;
        } else {
            ++p;
        }
    }
    const accompany::HarmonyModel& shipped = accompany::HarmonyModel::pop909();
    std::vector<double> expected(shipped.change_at.begin(), shipped.change_at.end());
    for (const auto& row : shipped.after)
        expected.insert(expected.end(), row.begin(), row.end());
    expected.push_back(shipped.chord_tone_share);
    ASSERT_EQ(printed.size(), expected.size()) << text;
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_NEAR(printed[i], expected[i], 1e-5 * std::max(1e-3, expected[i])) << i;
}

} // namespace
} // namespace duet
