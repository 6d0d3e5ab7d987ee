// `duet` with its window, as a user starts it: --screenshot opens the demo in the window (on the
// offscreen platform), plays, and writes a PNG of it; without any display it says to use
// --headless instead of failing inside Qt.
#include "duet_run.hpp"
#include "engine_fixture.hpp"

#include <QImage>
#include <fstream>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::engine::test {
namespace {

class DuetWindowCommand : public EngineJackTest {
protected:
    ScratchDir scratch{"duet-window-command"};
    const std::filesystem::path& dir = scratch.path;

    std::string on_server() const {
        return "--server " + server.name() + " --no-start-server --name-suffix " + suffix;
    }
};

TEST_F(DuetWindowCommand, AScreenshotOfTheDemoWindowIsWritten) {
    const std::filesystem::path png = dir / "window.png";
    const DuetRun run = run_duet("--demo --melody " + quoted(melody()) + " --screenshot " +
                                     quoted(png) + " --seconds 6 " + on_server(),
                                 "QT_QPA_PLATFORM=offscreen");
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("wrote " + png.string()), std::string::npos) << run.output;
    const QImage image(QString::fromStdString(png.string()));
    ASSERT_FALSE(image.isNull());
    EXPECT_GE(image.width(), 1000);
    EXPECT_GE(image.height(), 600);
    EXPECT_EQ(leftovers(), std::set<std::string>{}) << "the window closed its session";
}

TEST_F(DuetWindowCommand, WithoutADisplayItSaysToRunHeadless) {
    const DuetRun run =
        run_duet("--demo " + on_server(), "-u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM");
    EXPECT_EQ(run.status, 2) << run.output;
    EXPECT_NE(run.output.find("there is no display"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("--headless"), std::string::npos);
}

TEST_F(DuetWindowCommand, ACorruptSessionFileIsRefusedClearly) {
    const std::filesystem::path file = dir / "broken.json";
    std::ofstream(file) << "{";
    const DuetRun run = run_duet(quoted(file) + " " + on_server(), "QT_QPA_PLATFORM=offscreen");
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_NE(run.output.find(file.string()), std::string::npos) << run.output;
    EXPECT_EQ(leftovers(), std::set<std::string>{});
}

} // namespace
} // namespace duet::engine::test
