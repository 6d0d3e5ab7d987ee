// The window rides out the JACK server going away: it says so and empties the rack, and when a
// server of the same name returns, the session comes back as it was.
#include "engine/demo.hpp"
#include "engine_fixture.hpp"
#include "support/eventually.hpp"
#include "support/paths.hpp"
#include "widgets/plugin_strip.hpp"
#include "window/main_window.hpp"
#include "window_test.hpp"

#include <QAction>
#include <QApplication>
#include <QSignalSpy>
#include <QSpinBox>
#include <memory>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::window::test {
namespace {

using duet::test::eventually;
using namespace std::chrono_literals;

TEST(MainWindowServer, EmptiesWhenTheServerGoesAndFillsAgainWhenItReturns) {
    auto settings = engine::test::server_options();
    settings.name = "duet-window-return-" + std::to_string(getpid());
    auto server = std::make_unique<duet::test::JackServer>(settings);
    const std::string suffix = server->client_name("");

    WindowOptions options;
    options.rehearsal.server.name = server->name();
    options.rehearsal.server.may_start = false;
    options.rehearsal.helper_suffix = suffix;
    options.urdf = duet::test::resource("robot/ur5.urdf");
    options.settings_application = QStringLiteral("duet-window-test-%1").arg(getpid());
    MainWindow window(options);
    QSignalSpy lost(&window, &MainWindow::server_lost);
    QSignalSpy restored(&window, &MainWindow::server_restored);
    ASSERT_EQ(window.open_session(
                  engine::demo_session(duet::test::resource("melodies/frere_jacques.mid"), suffix)),
              QString());
    qobject_cast<QSpinBox*>(window.strips()[0]->control_widget("octave"))->setValue(5);
    // The supervisor's copy of the session is refreshed about once a second, by the window's
    // timer: let it run.
    eventually_shown([] { return false; }, 1500ms);
    ASSERT_NE(window.rehearsal(), nullptr);

    server->stop();
    ASSERT_TRUE(eventually_shown([&] { return lost.count() == 1; }));
    EXPECT_EQ(window.rehearsal(), nullptr);
    EXPECT_TRUE(window.strips().empty());
    EXPECT_FALSE(window.play_action()->isEnabled());
    EXPECT_TRUE(window.status_text().contains(QStringLiteral("went away")))
        << window.status_text().toStdString();

    server = std::make_unique<duet::test::JackServer>(settings);
    ASSERT_TRUE(eventually_shown([&] { return restored.count() == 1; }, 90s));
    ASSERT_NE(window.rehearsal(), nullptr);
    ASSERT_EQ(window.strips().size(), 3u);
    EXPECT_EQ(window.rehearsal()->accompanist()->control("octave"), 5.0f);
    EXPECT_EQ(qobject_cast<QSpinBox*>(window.strips()[0]->control_widget("octave"))->value(), 5);
    EXPECT_TRUE(window.play_action()->isEnabled());
}

} // namespace
} // namespace duet::window::test
