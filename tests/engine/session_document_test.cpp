// The open session as a document, as the window, the headless runner and the NSM link use it:
// opening never loses the open session, edits keep what counts as saved, and the robot's
// calibration goes into its state.
#include "engine/demo.hpp"
#include "engine/session_document.hpp"
#include "engine_fixture.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace duet::engine::test {
namespace {

using duet::test::eventually;
using namespace std::chrono_literals;

class SessionDocumentTest : public EngineJackTest {
protected:
    Session demo() const {
        return demo_session(duet::test::resource("melodies/frere_jacques.mid"), suffix);
    }
    /// Opens the demo, waits until the document has taken its baseline (a second after
    /// opening) and saves it to `file`; false when it never settled.
    bool open_saved_demo(SessionDocument& document, const std::filesystem::path& file) const {
        document.open(demo());
        if (!eventually([&] {
                document.check_dirty();
                return document.settled();
            }))
            return false;
        document.save(file);
        return !document.check_dirty();
    }
};

TEST_F(SessionDocumentTest, ASessionThatDoesNotOpenLeavesThePreviousOneAsItWas) {
    ScratchDir dir("session-document-fallback");
    SessionDocument document(options());
    ASSERT_TRUE(open_saved_demo(document, dir.path / "demo.json"));
    document.rehearsal()->accompanist()->set_control("octave", 5.0f);
    EXPECT_TRUE(document.check_dirty());

    Session broken = demo();
    broken.plugins[0].uri = "http://example.org/not-installed";
    EXPECT_THROW(document.open(broken, dir.path / "broken.json"), SessionDocumentError);
    // The previous session is open again, changed as it was, from its own file, still unsaved.
    ASSERT_NE(document.rehearsal(), nullptr);
    EXPECT_TRUE(document.reopen_problem().empty());
    EXPECT_EQ(document.file(), dir.path / "demo.json");
    EXPECT_EQ(document.rehearsal()->accompanist()->control("octave"), 5.0f);
    EXPECT_TRUE(document.check_dirty());
    document.close();
    EXPECT_FALSE(document.is_open());
    EXPECT_TRUE(leftovers().empty());
}

TEST_F(SessionDocumentTest, EditsReopenTheSessionAndKeepWhatCountsAsSaved) {
    ScratchDir dir("session-document-edits");
    SessionDocument document(options());
    ASSERT_TRUE(open_saved_demo(document, dir.path / "demo.json"));

    document.add_plugin(meter_uri);
    ASSERT_NE(document.rehearsal(), nullptr);
    ASSERT_EQ(document.rehearsal()->plugins().size(), 4u);
    EXPECT_EQ(document.rehearsal()->plugins()[3]->client_name(), "Duet Meter 2" + suffix);
    EXPECT_TRUE(document.check_dirty());
    EXPECT_EQ(document.file(), dir.path / "demo.json");

    // An edit that cannot be made changes nothing.
    EXPECT_THROW(document.add_plugin("http://example.org/not-installed"), SessionDocumentError);
    EXPECT_THROW(document.remove_plugin(9), SessionDocumentError);
    EXPECT_EQ(document.rehearsal()->plugins().size(), 4u);

    // Removing the plugin again gives the session that was saved.
    document.remove_plugin(3);
    ASSERT_EQ(document.rehearsal()->plugins().size(), 3u);
    EXPECT_TRUE(eventually([&] { return !document.check_dirty(); }));

    // The player's settings go into the session, which is then unsaved.
    PlayerSettings player = document.current().player;
    player.jitter = 0.007;
    document.set_player(player);
    EXPECT_EQ(document.current().player.jitter, 0.007);
    EXPECT_TRUE(document.check_dirty());
}

TEST_F(SessionDocumentTest, TheRobotsCalibrationGoesIntoItsState) {
    SessionDocument document(options());
    document.open(new_session(suffix));
    const std::vector<PluginEntry> plugins = document.current().plugins;
    const auto robot = std::find_if(plugins.begin(), plugins.end(),
                                    [](const PluginEntry& p) { return p.uri == robot_uri; });
    ASSERT_NE(robot, plugins.end());
    document.remove_plugin(static_cast<std::size_t>(robot - plugins.begin()));
    EXPECT_EQ(document.keyboard_calibration(), std::nullopt);
    EXPECT_THROW(document.apply_calibration({}), SessionDocumentError);

    document.open(demo());
    std::optional<robot::KeyboardCalibration> calibration = document.keyboard_calibration();
    ASSERT_TRUE(calibration.has_value());
    calibration->geometry.white_key_width *= 1.01;
    document.apply_calibration(*calibration);
    const std::optional<robot::KeyboardCalibration> back = document.keyboard_calibration();
    ASSERT_TRUE(back.has_value());
    EXPECT_DOUBLE_EQ(back->geometry.white_key_width, calibration->geometry.white_key_width);
}

} // namespace
} // namespace duet::engine::test
