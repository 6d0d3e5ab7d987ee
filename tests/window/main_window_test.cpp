// The rehearsal window on the offscreen platform over a private jackd, with the project's
// plugins: its widgets drive the real plugins, its meters follow a real run, its sessions
// round-trip through files, and it rides out the server going away.
#include "engine/demo.hpp"
#include "engine_fixture.hpp"
#include "host/host_error.hpp"
#include "robot/keyboard_file.hpp"
#include "support/eventually.hpp"
#include "support/paths.hpp"
#include "widgets/calibration_editor.hpp"
#include "widgets/chord_lane.hpp"
#include "widgets/meter_panel.hpp"
#include "widgets/piano_roll_view.hpp"
#include "widgets/plugin_strip.hpp"
#include "widgets/robot_panel.hpp"
#include "window/main_window.hpp"
#include "window_test.hpp"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGuiApplication>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QTemporaryDir>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::window::test {
namespace {

using duet::engine::test::EngineJackTest;
using duet::test::eventually;
using namespace std::chrono_literals;

std::filesystem::path pictures() {
    const std::filesystem::path dir = duet::test::binary_dir() / "screenshots";
    std::filesystem::create_directories(dir);
    return dir;
}

class MainWindowTest : public EngineJackTest {
protected:
    MainWindowTest() {
        // Each test keeps its recent sessions to itself.
        settings_application = QStringLiteral("duet-window-test-%1").arg(getpid());
        QSettings(QStringLiteral("Duet"), settings_application).clear();
    }
    ~MainWindowTest() override { QSettings(QStringLiteral("Duet"), settings_application).clear(); }

    WindowOptions window_options() const {
        WindowOptions o;
        o.rehearsal = options();
        o.urdf = duet::test::resource("robot/ur5.urdf");
        o.settings_application = settings_application;
        return o;
    }

    engine::Session demo() const {
        return engine::demo_session(melody("frere_jacques.mid"), suffix);
    }

    /// The strip of the plugin whose client name starts with `name`.
    static ui::PluginStrip* strip(MainWindow& window, const std::string& name) {
        for (ui::PluginStrip* s : window.strips())
            if (s->title().toStdString().rfind(name, 0) == 0)
                return s;
        return nullptr;
    }

    QString settings_application;
    QTemporaryDir temporary;
};

TEST_F(MainWindowTest, TheDemoFillsTheRackWithAStripPerPlugin) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(demo()), QString());
    ASSERT_NE(window.rehearsal(), nullptr);
    ASSERT_EQ(window.strips().size(), 3u);
    EXPECT_EQ(window.strips()[0]->title().toStdString(), "Duet Accompanist" + suffix);
    EXPECT_EQ(window.strips()[1]->title().toStdString(), "Duet Robot" + suffix);
    EXPECT_EQ(window.strips()[2]->title().toStdString(), "Duet Meter" + suffix);
    EXPECT_TRUE(window.play_action()->isEnabled());
    EXPECT_TRUE(window.record_action()->isEnabled());
    EXPECT_FALSE(window.export_action()->isEnabled()) << "nothing recorded yet";
    EXPECT_TRUE(window.windowTitle().startsWith("New session"));
    // The robot panel reads the robot plugin: simulation mode, joint angles shown.
    ASSERT_TRUE(eventually_shown(
        [&] { return window.robot_panel()->joint_label(0)->text() != QStringLiteral("–"); }));
    EXPECT_EQ(window.robot_panel()->mode_box()->currentText(), QStringLiteral("Simulation"));
}

TEST_F(MainWindowTest, AStripsControlsChangeThePluginsSettings) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(demo()), QString());
    ui::PluginStrip* accompanist = strip(window, "Duet Accompanist");
    ASSERT_NE(accompanist, nullptr);
    auto* octave = qobject_cast<QSpinBox*>(accompanist->control_widget("octave"));
    ASSERT_NE(octave, nullptr);
    octave->setValue(5);
    host::JackInstance* plugin = window.rehearsal()->accompanist();
    EXPECT_FLOAT_EQ(plugin->control("octave"), 5.0f);
    auto* tempo = qobject_cast<QSlider*>(accompanist->control_widget("tempo"));
    ASSERT_NE(tempo, nullptr);
    tempo->setValue(ui::PluginStrip::kSliderSteps / 2); // 165 BPM, half way from 30 to 300
    EXPECT_FLOAT_EQ(plugin->control("tempo"), 165.0f);
    // The plugin took it: its tracked tempo (the prior while no phrase runs) shows it, and the
    // chord lane reads it back.
    EXPECT_TRUE(eventually_shown([&] {
        return window.chord_lane()->tempo().startsWith(QStringLiteral("165"));
    })) << window.chord_lane()->tempo().toStdString();
    // The robot's mode from the robot panel.
    QComboBox* mode = window.robot_panel()->mode_box();
    const int emulator = mode->findText(QStringLiteral("Emulator"));
    ASSERT_GE(emulator, 0);
    mode->setCurrentIndex(emulator);
    emit mode->activated(emulator);
    EXPECT_FLOAT_EQ(window.rehearsal()->robot()->control("mode"),
                    engine::robot_mode_value("emulator"));
    EXPECT_EQ(window.rehearsal()->capture().robot.mode, "emulator");
}

TEST_F(MainWindowTest, AMelodyPlayedMovesTheChordLaneTheMetersAndThePianoRoll) {
    MainWindow window(window_options());
    window.resize(1400, 860);
    window.show();
    ASSERT_EQ(window.open_session(demo()), QString());
    window.transport()->play(0.5);
    // Frère Jacques at its tempo: chords from bar 2, the meter's numbers once bars are measured.
    ASSERT_TRUE(
        eventually_shown([&] { return window.meter_panel()->time_gaps().size() >= 3; }, 60s))
        << "bars measured: " << window.meter_panel()->bars_text().toStdString();
    // The chart follows the meter's own messages: each point at its bar's number, and bar 1 has
    // no chord to measure.
    EXPECT_GE(window.meter_panel()->time_gaps().front().x(), 2.0);
    // The chord lane shows what the accompanist weighed for the bar it last decided.
    EXPECT_TRUE(window.chord_lane()->candidates().startsWith("bar "))
        << window.chord_lane()->candidates().toStdString();
    EXPECT_NE(window.meter_panel()->si_text(), QStringLiteral("–"));
    EXPECT_NE(window.meter_panel()->mae_text(), QStringLiteral("–"));
    EXPECT_NE(window.meter_panel()->mean_abs_tg_text(), QStringLiteral("–"));
    // What is measured is what sounds: the simulated arm's keys.
    EXPECT_TRUE(window.meter_panel()->partner_text().contains(QStringLiteral("the arm's keys")))
        << window.meter_panel()->partner_text().toStdString();
    EXPECT_FALSE(window.chord_lane()->history().isEmpty());
    EXPECT_NE(window.chord_lane()->bar(), QStringLiteral("Bar –"));
    EXPECT_GT(window.piano_roll()->visible_human(), 0u);
    EXPECT_GT(window.piano_roll()->visible_partner(), 0u);
    EXPECT_TRUE(window.stop_action()->isEnabled());
    const QImage shot = window.grab().toImage();
    const QString name = QStringLiteral("main-window-%1.png").arg(QGuiApplication::platformName());
    shot.save(QString::fromStdString((pictures() / name.toStdString()).string()));
    EXPECT_GT(shot.width(), 0);

    // Stopped, the player says so and the stop action goes grey.
    window.stop_action()->trigger();
    EXPECT_TRUE(eventually_shown([&] { return !window.transport()->playing(); }));
    EXPECT_TRUE(eventually_shown([&] { return !window.stop_action()->isEnabled(); }));
}

TEST_F(MainWindowTest, ARecordedTakeIsExportedAsMidiJsonAndWav) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(demo()), QString());
    window.record_action()->setChecked(true);
    EXPECT_TRUE(window.transport()->recording());
    window.play_action()->trigger();
    // Three bars with chords (bar 2 on), then the take ends.
    ASSERT_TRUE(eventually_shown(
        [&] {
            const auto take = window.transport()->take();
            return take && take->chords.size() >= 9;
        },
        60s));
    window.record_action()->setChecked(false);
    EXPECT_FALSE(window.transport()->recording());
    ASSERT_TRUE(window.export_action()->isEnabled());
    const QString dir = temporary.filePath(QStringLiteral("take"));
    ASSERT_EQ(window.export_take_to(dir), QString());
    const std::filesystem::path out = dir.toStdString();
    for (const char* name : {"take.mid", "take.json", "take.wav"})
        EXPECT_TRUE(std::filesystem::is_regular_file(out / name)) << name;
    std::ifstream json(out / "take.json");
    const nlohmann::json take = nlohmann::json::parse(json);
    EXPECT_GE(take.at("chord_notes").get<int>(), 9);
    EXPECT_GT(take.at("melody_notes").get<int>(), 0);
    // The take starts with the player: its first melody note is at (about) 0.
    const auto first = window.transport()->take()->melody.front().on;
    EXPECT_NEAR(first, 0.0, 0.05);
}

TEST_F(MainWindowTest, ASavedSessionOpensAgainAsItWas) {
    const std::filesystem::path file = temporary.filePath(QStringLiteral("s.json")).toStdString();
    engine::Session saved;
    {
        MainWindow window(window_options());
        ASSERT_EQ(window.open_session(demo()), QString());
        qobject_cast<QSpinBox*>(strip(window, "Duet Accompanist")->control_widget("octave"))
            ->setValue(5);
        QComboBox* model =
            qobject_cast<QComboBox*>(strip(window, "Duet Accompanist")->control_widget("model"));
        model->setCurrentIndex(1);
        emit model->activated(1);
        strip(window, "Duet Meter")->setChecked(false); // bypassed
        EXPECT_TRUE(window.rehearsal()->meter()->bypassed());
        // Connections are in the graph after a moment.
        ASSERT_TRUE(
            eventually_shown([&] { return window.rehearsal()->connections().size() >= 5; }));
        window.check_dirty();
        ASSERT_EQ(window.save_to(file), QString());
        EXPECT_FALSE(window.dirty());
        EXPECT_TRUE(window.windowTitle().startsWith("s.json"));
        saved = engine::Session::load(file);
        EXPECT_EQ(window.recent().files().value(0).toStdString(),
                  std::filesystem::absolute(file).string());
    }
    EXPECT_EQ(saved.plugins.at(0).controls.at("octave"), 5.0f);
    EXPECT_EQ(saved.plugins.at(0).controls.at("model"), 1.0f);
    EXPECT_TRUE(saved.plugins.at(2).bypassed);
    EXPECT_FALSE(saved.plugins.at(0).bypassed);

    MainWindow window(window_options());
    ASSERT_EQ(window.open_file(file), QString());
    EXPECT_EQ(window.current_file(), file);
    EXPECT_EQ(window.rehearsal()->accompanist()->control("octave"), 5.0f);
    EXPECT_TRUE(window.rehearsal()->meter()->bypassed());
    EXPECT_FALSE(strip(window, "Duet Meter")->isChecked());
    EXPECT_EQ(qobject_cast<QSpinBox*>(strip(window, "Duet Accompanist")->control_widget("octave"))
                  ->value(),
              5);
    ASSERT_TRUE(
        eventually_shown([&] { return window.rehearsal()->connections() == saved.connections; }));
    EXPECT_EQ(window.rehearsal()->capture(), saved);
}

TEST_F(MainWindowTest, ACorruptOrNewerSessionFileChangesNothing) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(demo()), QString());
    const engine::Rehearsal* before = window.rehearsal();
    const std::filesystem::path corrupt =
        temporary.filePath(QStringLiteral("corrupt.json")).toStdString();
    std::ofstream(corrupt) << "{\"format\": \"duet-session\", \"version\": 1, \"plugins\": [";
    const QString error = window.open_file(corrupt);
    EXPECT_TRUE(error.contains(QString::fromStdString(corrupt.string()))) << error.toStdString();
    const std::filesystem::path newer =
        temporary.filePath(QStringLiteral("newer.json")).toStdString();
    std::ofstream(newer) << R"({"format": "duet-session", "version": 99})";
    EXPECT_TRUE(window.open_file(newer).contains(QStringLiteral("version")));
    EXPECT_EQ(window.rehearsal(), before) << "the open session was not touched";
    EXPECT_EQ(window.strips().size(), 3u);
    EXPECT_TRUE(window.recent().files().isEmpty());
}

TEST_F(MainWindowTest, UnsavedChangesAreAskedAboutBeforeClosing) {
    MainWindow window(window_options());
    window.show();
    ASSERT_EQ(window.open_session(demo()), QString());
    // Once the baseline is taken (a second after opening), a change makes the session dirty.
    eventually_shown([] { return false; }, 1200ms);
    window.check_dirty();
    ASSERT_FALSE(window.dirty());
    qobject_cast<QSpinBox*>(strip(window, "Duet Accompanist")->control_widget("octave"))
        ->setValue(6);
    window.check_dirty();
    ASSERT_TRUE(window.dirty());
    EXPECT_TRUE(window.windowTitle().contains(QStringLiteral("*")));

    int asked = 0;
    window.set_unsaved_prompt([&](const QString&) {
        ++asked;
        return MainWindow::UnsavedChoice::cancel;
    });
    EXPECT_FALSE(window.close());
    EXPECT_EQ(asked, 1);
    EXPECT_NE(window.rehearsal(), nullptr) << "cancelled: the session stays open";

    window.set_unsaved_prompt([&](const QString&) {
        ++asked;
        return MainWindow::UnsavedChoice::discard;
    });
    EXPECT_TRUE(window.close());
    EXPECT_EQ(asked, 2);
}

TEST_F(MainWindowTest, ResetPhraseStartsTheBarsAgain) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(demo()), QString());
    window.transport()->play(0.5);
    ASSERT_TRUE(eventually_shown(
        [&] { return window.rehearsal()->accompanist()->control("bar") >= 3.0f; }, 60s));
    window.reset_action()->trigger();
    // The phrase ended: the accompanist's bar went back to 0 or restarted at 1 with the next note.
    EXPECT_TRUE(eventually_shown(
        [&] { return window.rehearsal()->accompanist()->control("bar") <= 1.0f; }));
    EXPECT_TRUE(eventually_shown([&] {
        return window.rehearsal()->accompanist()->control("reset") == 0.0f;
    })) << "the trigger drops again";
}

TEST_F(MainWindowTest, ThePlayersMelodyDriftAndJitterAreChosenInTheWindow) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(engine::new_session(suffix)), QString());
    EXPECT_FALSE(window.play_action()->isEnabled()) << "a new session has no player";
    eventually_shown([] { return false; }, 1200ms);
    window.check_dirty();
    ASSERT_FALSE(window.dirty());

    engine::PlayerSettings player = window.rehearsal()->capture().player;
    player.enabled = true;
    player.melody = melody("frere_jacques.mid").string();
    player.drift = 0.1;
    player.jitter = 0.01;
    ASSERT_EQ(window.set_player(player), QString());
    ASSERT_NE(window.transport(), nullptr);
    EXPECT_TRUE(window.transport()->has_player());
    EXPECT_TRUE(window.play_action()->isEnabled());
    EXPECT_EQ(window.rehearsal()->capture().player, player);
    EXPECT_TRUE(window.dirty()) << "the player changed since the session was opened";
    // Drift and jitter moved the onsets away from the written ones (the same player without them).
    const std::vector<midi::Note> performed = window.rehearsal()->performance();
    engine::PlayerSettings exact = player;
    exact.drift = 0.0;
    exact.jitter = 0.0;
    ASSERT_EQ(window.set_player(exact), QString());
    const std::vector<midi::Note> written = window.rehearsal()->performance();
    ASSERT_EQ(performed.size(), written.size());
    std::size_t moved = 0;
    for (std::size_t i = 0; i < written.size(); ++i)
        moved += std::abs(performed[i].on - written[i].on) > 0.001 ? 1 : 0;
    EXPECT_GT(moved, written.size() / 2);
    ASSERT_EQ(window.set_player(player), QString());

    // A melody that is not there: the error names it and the session stays as it was.
    engine::PlayerSettings missing = player;
    missing.melody = "no-such-melody.mid";
    const QString error = window.set_player(missing);
    EXPECT_TRUE(error.contains(QStringLiteral("no-such-melody.mid"))) << error.toStdString();
    ASSERT_NE(window.rehearsal(), nullptr);
    EXPECT_EQ(window.rehearsal()->capture().player, player);
}

TEST_F(MainWindowTest, PluginsAreAddedAndRemovedWithTheirConnections) {
    MainWindow window(window_options());
    ASSERT_EQ(window.open_session(demo()), QString());
    ASSERT_TRUE(eventually_shown([&] { return window.rehearsal()->connections().size() >= 5; }));
    // A second meter: its own JACK client, named after the plugin.
    ASSERT_EQ(window.add_plugin(engine::meter_uri), QString());
    ASSERT_EQ(window.strips().size(), 4u);
    EXPECT_EQ(window.strips()[3]->title().toStdString(), "Duet Meter 2" + suffix);
    EXPECT_EQ(window.rehearsal()->plugins()[3]->client_name(), "Duet Meter 2" + suffix);
    EXPECT_TRUE(window.dirty());
    EXPECT_TRUE(window.add_plugin("http://example.org/not-installed").contains("not-installed"));
    EXPECT_EQ(window.strips().size(), 4u);

    // Without the accompanist there is nothing to record, and none of its connections is left.
    ASSERT_EQ(window.remove_plugin(0), QString());
    ASSERT_EQ(window.strips().size(), 3u);
    EXPECT_EQ(window.rehearsal()->accompanist(), nullptr);
    EXPECT_FALSE(window.record_action()->isEnabled());
    for (const engine::Connection& c : window.rehearsal()->capture().connections) {
        EXPECT_EQ(c.source.find("Duet Accompanist"), std::string::npos) << c.source;
        EXPECT_EQ(c.destination.find("Duet Accompanist"), std::string::npos) << c.destination;
    }
    EXPECT_FALSE(window.remove_plugin(7).isEmpty());
}

TEST_F(MainWindowTest, TheRobotsAddressIsEditedInItsStripAndKeptInTheSession) {
    const std::filesystem::path file = temporary.filePath(QStringLiteral("a.json")).toStdString();
    const std::string host_uri = "http://duet-music.org/plugins/robot#host";
    const std::string port_uri = "http://duet-music.org/plugins/robot#rtdePort";
    {
        MainWindow window(window_options());
        ASSERT_EQ(window.open_session(demo()), QString());
        ui::PluginStrip* robot = strip(window, "Duet Robot");
        ASSERT_NE(robot, nullptr);
        auto* host = qobject_cast<QLineEdit*>(robot->parameter_widget(host_uri));
        auto* port = qobject_cast<QSpinBox*>(robot->parameter_widget(port_uri));
        ASSERT_NE(host, nullptr);
        ASSERT_NE(port, nullptr);
        EXPECT_EQ(port->value(), 30004);
        host->setText(QStringLiteral("ur5.lab.example"));
        emit host->editingFinished();
        port->setValue(30010);
        // The plugin takes them as patch:Set in its next period, and keeps them in its state.
        host::JackInstance* plugin = window.rehearsal()->robot();
        EXPECT_TRUE(eventually_shown([&] {
            return plugin->parameter(host_uri) ==
                       host::ParameterValue{std::string("ur5.lab.example")} &&
                   plugin->parameter(port_uri) == host::ParameterValue{std::int32_t{30010}};
        }));
        ASSERT_EQ(window.save_to(file), QString());
    }
    MainWindow window(window_options());
    ASSERT_EQ(window.open_file(file), QString());
    ui::PluginStrip* robot = strip(window, "Duet Robot");
    ASSERT_NE(robot, nullptr);
    auto* host = qobject_cast<QLineEdit*>(robot->parameter_widget(host_uri));
    ASSERT_NE(host, nullptr);
    EXPECT_EQ(host->text().toStdString(), "ur5.lab.example");
    EXPECT_EQ(qobject_cast<QSpinBox*>(robot->parameter_widget(port_uri))->value(), 30010);
}

TEST_F(MainWindowTest, TheKeyboardCalibrationReachesTheRobotAndTheSession) {
    const std::filesystem::path file = temporary.filePath(QStringLiteral("k.json")).toStdString();
    robot::KeyboardCalibration wanted;
    {
        MainWindow window(window_options());
        ASSERT_EQ(window.open_session(demo()), QString());
        const std::optional<robot::KeyboardCalibration> before = window.keyboard_calibration();
        ASSERT_TRUE(before);
        EXPECT_EQ(robot::serialize_keyboard(*before),
                  robot::serialize_keyboard(robot::KeyboardCalibration{}));

        // Through the editor, as a user would: a wider key, the reference pose from the arm.
        ui::CalibrationEditor* editor = window.open_calibration_editor();
        ASSERT_NE(editor, nullptr);
        editor->white_key_width()->setValue(24.0);
        ASSERT_TRUE(eventually_shown(
            [&] { return window.rehearsal()->robot()->control("joint_2") != 0.0f; }));
        editor->use_pose_button()->click();
        wanted = editor->calibration();
        EXPECT_DOUBLE_EQ(wanted.geometry.white_key_width, 0.024);
        editor->accept();
        const std::optional<robot::KeyboardCalibration> after = window.keyboard_calibration();
        ASSERT_TRUE(after);
        EXPECT_EQ(robot::serialize_keyboard(*after), robot::serialize_keyboard(wanted));
        // The arm runs again with it.
        EXPECT_TRUE(eventually_shown([&] {
            return window.robot_panel()->status_label()->text() == QStringLiteral("Running");
        })) << window.robot_panel()->status_label()->text().toStdString();

        // A calibration the plugin cannot use is refused and changes nothing.
        EXPECT_THROW(window.rehearsal()->robot()->restore_state_string(
                         "http://duet-music.org/plugins/robot#keyboard", "{}"),
                     host::StateError);
        robot::KeyboardCalibration narrow = wanted;
        narrow.geometry.white_key_width = 0.005;
        EXPECT_FALSE(window.apply_calibration(narrow).isEmpty());
        EXPECT_EQ(robot::serialize_keyboard(*window.keyboard_calibration()),
                  robot::serialize_keyboard(wanted));
        ASSERT_EQ(window.save_to(file), QString());
    }
    MainWindow window(window_options());
    ASSERT_EQ(window.open_file(file), QString());
    const std::optional<robot::KeyboardCalibration> reopened = window.keyboard_calibration();
    ASSERT_TRUE(reopened);
    EXPECT_EQ(robot::serialize_keyboard(*reopened), robot::serialize_keyboard(wanted));
}

} // namespace
} // namespace duet::window::test
