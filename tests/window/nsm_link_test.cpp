// The window under a session manager: a fake NSM server (real OSC over UDP loopback) opens a new
// session in a folder of its choosing, the window keeps it there and saves it on command, tells
// the manager when it has unsaved changes, and opens the same session again later.
#include "engine_fixture.hpp"
#include "fake_nsm_server.hpp"
#include "support/eventually.hpp"
#include "support/paths.hpp"
#include "widgets/plugin_strip.hpp"
#include "window/main_window.hpp"
#include "window/nsm_link.hpp"
#include "window_test.hpp"

#include <QAction>
#include <QApplication>
#include <QSpinBox>
#include <QTemporaryDir>
#include <fstream>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::window::test {
namespace {

using duet::engine::test::EngineJackTest;
using duet::nsm::test::FakeNsmServer;
using namespace std::chrono_literals;

class NsmLinkTest : public EngineJackTest {
protected:
    WindowOptions window_options() const {
        WindowOptions o;
        o.rehearsal = options();
        o.urdf = duet::test::resource("robot/ur5.urdf");
        o.session_managed = true;
        o.settings_application = QStringLiteral("duet-window-nsm-test-%1").arg(getpid());
        return o;
    }

    /// Runs Qt (the link's poll timer, the window's) and the fake server until `condition`.
    template <class Condition>
    bool until(Condition condition, std::chrono::milliseconds limit = 30s) {
        return eventually_shown(
            [&] {
                fake.poll();
                return condition();
            },
            limit);
    }

    /// The last /reply or /error the fake server received for `path`, as "reply" or "error".
    std::string answer_to(const std::string& path) const {
        for (auto it = fake.received().rbegin(); it != fake.received().rend(); ++it)
            if ((it->path == "/reply" || it->path == "/error") && !it->args.empty() &&
                std::get<std::string>(it->args[0]) == path)
                return it->path == "/reply" ? "reply" : "error";
        return {};
    }

    FakeNsmServer fake;
    QTemporaryDir temporary;
};

TEST_F(NsmLinkTest, TheManagerOpensSavesAndReopensTheSession) {
    const std::string project = temporary.filePath(QStringLiteral("Duet.nABCD")).toStdString();
    engine::Session saved;
    {
        MainWindow window(window_options());
        // Under a manager: no New, Open or Save As.
        EXPECT_FALSE(window.new_action()->isVisible());
        EXPECT_FALSE(window.open_action()->isVisible());
        EXPECT_FALSE(window.save_as_action()->isVisible());
        NsmLink link(window, fake.url(), "duet");
        ASSERT_TRUE(until([&] { return fake.count("/nsm/server/announce") == 1; }));
        const auto& announce = fake.received().front();
        EXPECT_EQ(std::get<std::string>(announce.args[0]), "Duet");
        EXPECT_EQ(std::get<std::string>(announce.args[1]), ":switch:dirty:message:");
        EXPECT_EQ(std::get<std::string>(announce.args[2]), "duet");
        fake.reply_announce(link.client().port(), "Welcome", "Fake Session Manager",
                            ":server-control:");
        ASSERT_TRUE(until([&] { return link.client().announced(); }));
        EXPECT_EQ(window.rehearsal(), nullptr) << "nothing opens before the manager says so";

        fake.open(link.client().port(), project, "Rehearsal", "nABCD");
        ASSERT_TRUE(until([&] { return !answer_to("/nsm/client/open").empty(); }, 60s));
        ASSERT_EQ(answer_to("/nsm/client/open"), "reply");
        ASSERT_NE(window.rehearsal(), nullptr);
        EXPECT_EQ(link.session_file(), std::filesystem::path(project) / "session.json");
        EXPECT_TRUE(std::filesystem::is_regular_file(link.session_file()))
            << "a new session is saved where the manager said at once";

        // A change is reported as unsaved; the manager's save writes it and makes it clean.
        until([] { return false; }, 1200ms); // the window takes its baseline a second after
        window.check_dirty();
        ASSERT_FALSE(window.dirty());
        qobject_cast<QSpinBox*>(window.strips()[0]->control_widget("octave"))->setValue(2);
        window.check_dirty();
        ASSERT_TRUE(window.dirty());
        ASSERT_TRUE(until([&] { return fake.count("/nsm/client/is_dirty") == 1; }));
        fake.send_empty(link.client().port(), "/nsm/client/save");
        ASSERT_TRUE(until([&] { return !answer_to("/nsm/client/save").empty(); }));
        EXPECT_EQ(answer_to("/nsm/client/save"), "reply");
        EXPECT_FALSE(window.dirty());
        saved = engine::Session::load(link.session_file());
        EXPECT_EQ(saved.plugins.at(0).controls.at("octave"), 2.0f);
        window.close_session();
    }

    // The next time the manager starts Duet for this project, the session comes back.
    MainWindow window(window_options());
    NsmLink link(window, fake.url(), "duet");
    ASSERT_TRUE(until([&] { return fake.count("/nsm/server/announce") == 2; }));
    fake.reply_announce(link.client().port(), "Welcome", "Fake Session Manager", "");
    ASSERT_TRUE(until([&] { return link.client().announced(); }));
    const std::size_t before = fake.received().size();
    fake.open(link.client().port(), project, "Rehearsal", "nABCD");
    ASSERT_TRUE(until(
        [&] { return fake.received().size() > before && !answer_to("/nsm/client/open").empty(); },
        60s));
    ASSERT_NE(window.rehearsal(), nullptr);
    EXPECT_EQ(window.rehearsal()->accompanist()->control("octave"), 2.0f);
}

TEST_F(NsmLinkTest, ACorruptProjectIsAnErrorAndOpensNothing) {
    const std::filesystem::path project =
        temporary.filePath(QStringLiteral("Broken")).toStdString();
    std::filesystem::create_directories(project);
    std::ofstream(project / "session.json") << "not a session";
    MainWindow window(window_options());
    NsmLink link(window, fake.url(), "duet");
    ASSERT_TRUE(until([&] { return fake.count("/nsm/server/announce") == 1; }));
    fake.reply_announce(link.client().port(), "Welcome", "Fake Session Manager", "");
    ASSERT_TRUE(until([&] { return link.client().announced(); }));
    fake.open(link.client().port(), project.string(), "Broken", "nEFGH");
    ASSERT_TRUE(until([&] { return !answer_to("/nsm/client/open").empty(); }));
    EXPECT_EQ(answer_to("/nsm/client/open"), "error");
    const auto& error = fake.received().back();
    ASSERT_EQ(error.path, "/error");
    EXPECT_EQ(std::get<int>(error.args.at(1)), -9); // ERR_BAD_PROJECT
    EXPECT_NE(std::get<std::string>(error.args.at(2)).find("session.json"), std::string::npos);
    EXPECT_EQ(window.rehearsal(), nullptr);
}

} // namespace
} // namespace duet::window::test
