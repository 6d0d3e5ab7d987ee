// duet-cli robot-plan on a take rendered by duet-cli render (its take.json), run as a user runs
// them.
#include "cli_runner.hpp"
#include "support/paths.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#ifdef DUET_HAVE_PLOTS
#include <QImage>
#include <QString>
#endif

#include <gtest/gtest.h>

namespace duet {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using test::read_text;
using test::run_cli;

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ','))
            cells.push_back(cell);
        if (!line.empty() && line.back() == ',')
            cells.emplace_back();
        rows.push_back(cells);
    }
    return rows;
}

TEST(RobotPlanCommand, PlansARenderedTakeAndItsSummaryMatchesItsFiles) {
    const fs::path dir = test::binary_dir() / "robot_plan_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path take = dir / "twinkle";
    // Rendered with the arm in the chain: cued with the lead it asked for (about 0.97 s at 125 Hz:
    // its stroke, the longest chord switch, a control cycle and a period).
    ASSERT_EQ(run_cli("render '" + test::resource("melodies/twinkle_twinkle.mid").string() +
                          "' -o '" + take.string() + "' --model template --no-wav",
                      dir / "render.log"),
              0)
        << read_text(dir / "render.log");
    const fs::path out = dir / "plan";
    ASSERT_EQ(run_cli("robot-plan '" + (take / "take.json").string() + "' -o '" + out.string() +
                          "' --plot-width 640 --plot-height 360",
                      dir / "plan.log"),
              0)
        << read_text(dir / "plan.log");
    const std::string log = read_text(dir / "plan.log");
    EXPECT_NE(log.find("no fault"), std::string::npos) << log;
    EXPECT_NE(log.find("limit violations: 0"), std::string::npos) << log;

    // The strokes the arm sounded in the take are the times the plan must meet.
    const json rendered = json::parse(read_text(take / "take.json"));
    std::vector<double> intended;
    for (const json& stroke : rendered["strokes"])
        intended.push_back(stroke["time"].get<double>());
    ASSERT_FALSE(intended.empty());
    const double lead = rendered["accompanist_controls"]["lead"].get<double>();

    const json summary = json::parse(read_text(out / "robot_plan.json"));
    EXPECT_EQ(summary["rate_hz"], 125);
    EXPECT_DOUBLE_EQ(summary["lead"]["take"].get<double>(), lead);
    EXPECT_LE(summary["lead"]["required"].get<double>(), lead);
    EXPECT_EQ(summary["strokes_not_triads"], 0);
    EXPECT_EQ(summary["strokes_planned"].get<std::size_t>(), intended.size());
    EXPECT_EQ(summary["strokes_sounded"].get<std::size_t>(), intended.size());
    EXPECT_EQ(summary["late_strokes"], 0);
    EXPECT_EQ(summary["stray_notes"], 0);
    EXPECT_TRUE(summary["fault"].is_null());
    EXPECT_EQ(summary["limit_violations"], 0);

    // keys.csv: a row per stroke with its intended time and error; the summary's mean and max
    // are those of its errors.
    const auto keys = read_csv(out / "keys.csv");
    ASSERT_EQ(keys.size(), intended.size() + 1);
    EXPECT_EQ(keys[0][0], "stroke");
    double sum = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < intended.size(); ++i) {
        const auto& row = keys[i + 1];
        ASSERT_EQ(row.size(), 13u) << "row " << i + 1;
        EXPECT_NEAR(std::stod(row[2]), intended[i], 1e-4);
        const double error = std::stod(row[12]) / 1000.0;
        EXPECT_LT(std::abs(error), 0.002) << "stroke " << i + 1;
        sum += std::abs(error);
        worst = std::max(worst, std::abs(error));
    }
    // The CSV rounds errors to a microsecond.
    EXPECT_NEAR(summary["contact_error"]["mean_abs"].get<double>(), sum / intended.size(), 2e-6);
    EXPECT_NEAR(summary["contact_error"]["max_abs"].get<double>(), worst, 2e-6);

    // joints.csv: a row per servo period (8 ms), six commanded and six simulated joints.
    const auto joints = read_csv(out / "joints.csv");
    ASSERT_GT(joints.size(), 100u);
    EXPECT_EQ(joints[0].size(), 17u);
    EXPECT_NEAR(std::stod(joints[2][0]) - std::stod(joints[1][0]), 0.008, 1e-6);
    EXPECT_GT(std::stod(joints.back()[0]), intended.back());

#ifdef DUET_HAVE_PLOTS
    for (const char* name : {"joint_angles.png", "keyboard_path.png"}) {
        const QImage image(QString::fromStdString((out / name).string()));
        EXPECT_EQ(image.width(), 640) << name;
        EXPECT_EQ(image.height(), 360) << name;
    }
    EXPECT_TRUE(summary["plots"]["written"].get<bool>());
#else
    EXPECT_FALSE(summary["plots"]["written"].get<bool>());
#endif
}

TEST(RobotPlanCommand, AShortLeadIsReportedLate) {
    const fs::path dir = test::binary_dir() / "robot_plan_late_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path take = dir / "ode";
    // Without the arm the chords are decided at the bar line: lead 0.
    ASSERT_EQ(run_cli("render '" + test::resource("melodies/ode_to_joy.mid").string() + "' -o '" +
                          take.string() + "' --model template --no-wav --no-arm",
                      dir / "render.log"),
              0)
        << read_text(dir / "render.log");
    ASSERT_EQ(run_cli("robot-plan '" + (take / "take.json").string() + "' --no-plots --rate 500",
                      dir / "plan.log"),
              0)
        << read_text(dir / "plan.log");
    const json summary = json::parse(read_text(take / "take-robot" / "robot_plan.json"));
    EXPECT_EQ(summary["rate_hz"], 500);
    EXPECT_EQ(summary["lead"]["take"], 0.0);
    EXPECT_EQ(summary["late_strokes"], summary["strokes_planned"]);
    EXPECT_GT(summary["contact_error"]["mean_abs"].get<double>(), 0.25);
    EXPECT_FALSE(summary["plots"]["written"].get<bool>());
    EXPECT_FALSE(fs::exists(take / "take-robot" / "joint_angles.png"));
}

TEST(RobotPlanCommand, RefusesBadInputWithAClearMessage) {
    const fs::path dir = test::binary_dir() / "robot_plan_bad_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "not.json") << "bars: none";
    EXPECT_NE(run_cli("robot-plan '" + (dir / "not.json").string() + "'", dir / "a.log"), 0);
    EXPECT_NE(read_text(dir / "a.log").find("not JSON"), std::string::npos)
        << read_text(dir / "a.log");
    std::ofstream(dir / "chord.json")
        << R"({"accompanist_controls": {"lead": 1}, "strokes": [{"time": 1, "keys": "C"}]})";
    EXPECT_NE(run_cli("robot-plan '" + (dir / "chord.json").string() + "'", dir / "b.log"), 0);
    EXPECT_NE(read_text(dir / "b.log").find("strokes[0].keys is missing or not an array"),
              std::string::npos)
        << read_text(dir / "b.log");
    // The engine-only render's OUT.json: named as not a take.
    std::ofstream(dir / "old.json") << R"({"settings": {"lead": 1}, "bars": []})";
    EXPECT_NE(run_cli("robot-plan '" + (dir / "old.json").string() + "'", dir / "e.log"), 0);
    EXPECT_NE(read_text(dir / "e.log").find("no \"accompanist_controls\" object"),
              std::string::npos)
        << read_text(dir / "e.log");
    EXPECT_NE(
        run_cli("robot-plan '" + (dir / "chord.json").string() + "' --rate 200", dir / "c.log"), 0);
    EXPECT_NE(read_text(dir / "c.log").find("--rate"), std::string::npos);
    EXPECT_NE(run_cli("robot-plan '" + (dir / "missing.json").string() + "'", dir / "d.log"), 0);
    EXPECT_NE(read_text(dir / "d.log").find("cannot be read"), std::string::npos);
}

} // namespace
} // namespace duet
