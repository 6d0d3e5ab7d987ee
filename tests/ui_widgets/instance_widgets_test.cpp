// The widgets over real plugin instances, each a JACK client on a private jackd: the strip is
// built from what the running instance describes, and moving a widget changes the plugin.
#include "jack_fixture.hpp"
#include "robot_uris.hpp"
#include "snapshot.hpp"
#include "support/eventually.hpp"
#include "support/paths.hpp"
#include "widgets/emergency_stop_button.hpp"
#include "widgets/plugin_strip.hpp"
#include "widgets/robot_panel.hpp"
#include "window/instance_surface.hpp"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTest>

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

using duet::host::JackInstance;
using duet::test::eventually;
using duet::window::InstanceSurface;
namespace robot_plugin = duet::plugins::robot;

class InstanceWidgets : public host::test::HostJackTest {
protected:
    /// Polls `condition`, letting Qt handle its events in between.
    template <class Condition>
    bool eventually_shown(Condition condition) {
        return eventually([&] {
            QApplication::processEvents();
            return condition();
        });
    }
};

TEST_F(InstanceWidgets, TheAccompanistsStripMovesThePlugin) {
    JackInstance instance(world, host::test::accompanist_uri, options());
    InstanceSurface surface(world, instance);
    EXPECT_EQ(surface.name(), "Duet Accompanist");
    PluginStrip strip(surface);
    EXPECT_EQ(strip.title(), "Duet Accompanist");
    EXPECT_NE(qobject_cast<QSlider*>(strip.control_widget("tempo")), nullptr);
    EXPECT_NE(qobject_cast<QSpinBox*>(strip.control_widget("beats_per_bar")), nullptr);
    EXPECT_NE(qobject_cast<QCheckBox*>(strip.control_widget("anticipate")), nullptr);
    EXPECT_NE(qobject_cast<QComboBox*>(strip.control_widget("key")), nullptr);
    EXPECT_NE(qobject_cast<QComboBox*>(strip.control_widget("model")), nullptr);
    EXPECT_EQ(strip.control_widget("melody_in"), nullptr);

    // The tempo prior comes back on tracked_tempo while no phrase runs.
    ASSERT_TRUE(eventually([&] { return instance.control("tracked_tempo") == 90.0f; }));
    strip.refresh();
    EXPECT_EQ(strip.value_label("tracked_tempo")->text(), "90.0 BPM");
    auto* tempo = qobject_cast<QSlider*>(strip.control_widget("tempo"));
    tempo->setValue(PluginStrip::kSliderSteps / 2); // 165 BPM
    EXPECT_FLOAT_EQ(instance.control("tempo"), 165.0f);
    EXPECT_TRUE(eventually([&] { return instance.control("tracked_tempo") == 165.0f; }))
        << instance.control("tracked_tempo");
    strip.refresh();
    EXPECT_EQ(strip.value_label("tracked_tempo")->text(), "165.0 BPM");

    qobject_cast<QSpinBox*>(strip.control_widget("beats_per_bar"))->setValue(3);
    EXPECT_FLOAT_EQ(instance.control("beats_per_bar"), 3.0f);
    auto* model = qobject_cast<QComboBox*>(strip.control_widget("model"));
    model->setCurrentIndex(1);
    emit model->activated(1);
    EXPECT_FLOAT_EQ(instance.control("model"), 1.0f);
    EXPECT_TRUE(eventually([&] { return instance.pending_control_changes() == 0; }));
    save_snapshot(strip, "strip_accompanist_running");
}

TEST_F(InstanceWidgets, TheRobotsStripAndPanelStopTheArm) {
    JackInstance instance(world, robot_plugin::uris::plugin, options());
    InstanceSurface surface(world, instance);
    PluginStrip strip(surface);
    EXPECT_NE(qobject_cast<QComboBox*>(strip.control_widget("mode")), nullptr);
    EXPECT_NE(qobject_cast<QCheckBox*>(strip.control_widget("emergency_stop")), nullptr);
    EXPECT_NE(qobject_cast<QPushButton*>(strip.control_widget("reset")), nullptr);
    EXPECT_EQ(surface.find("joint_1")->unit, "rad");

    RobotPanel panel(robot::RobotModel::from_file(duet::test::resource("robot/ur5.urdf")));
    panel.set_surface(&surface);
    ASSERT_TRUE(eventually([&] {
        return instance.control(robot_plugin::symbols::status) == robot_plugin::statuses::running;
    }));
    panel.refresh();
    EXPECT_EQ(panel.status_label()->text(), "Running");
    EXPECT_NE(instance.control("joint_2"), 0.0f); // the arm hovers over the keyboard
    save_snapshot(panel, "robot_panel_running", {560, 620});

    // The button engages the stop and the arm stops; a second click releases it.
    EmergencyStopButton* stop = panel.stop_button();
    stop->click();
    EXPECT_FLOAT_EQ(instance.control(robot_plugin::symbols::emergency_stop), 1.0f);
    ASSERT_TRUE(eventually([&] {
        return instance.control(robot_plugin::symbols::status) ==
               robot_plugin::statuses::emergency_stop;
    }));
    panel.refresh();
    strip.refresh();
    EXPECT_EQ(panel.status_label()->text(), "Emergency stop");
    EXPECT_TRUE(qobject_cast<QCheckBox*>(strip.control_widget("emergency_stop"))->isChecked());
    stop->click();
    EXPECT_FLOAT_EQ(instance.control(robot_plugin::symbols::emergency_stop), 0.0f);
    ASSERT_TRUE(eventually([&] {
        return instance.control(robot_plugin::symbols::status) == robot_plugin::statuses::running;
    }));

    // Esc, with another window of the application active, engages it too.
    panel.show();
    QWidget other;
    other.show();
    other.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&other));
    QTest::keyClick(&other, Qt::Key_Escape);
    EXPECT_FLOAT_EQ(instance.control(robot_plugin::symbols::emergency_stop), 1.0f);
    ASSERT_TRUE(eventually([&] {
        return instance.control(robot_plugin::symbols::status) ==
               robot_plugin::statuses::emergency_stop;
    }));
    stop->click();
    EXPECT_FLOAT_EQ(instance.control(robot_plugin::symbols::emergency_stop), 0.0f);
    EXPECT_TRUE(eventually([&] {
        return instance.control(robot_plugin::symbols::status) == robot_plugin::statuses::running;
    }));

    // Reset rises, reaches the plugin, and drops on a later refresh.
    panel.reset_button()->click();
    EXPECT_FLOAT_EQ(instance.control(robot_plugin::symbols::reset), 1.0f);
    EXPECT_TRUE(eventually([&] {
        panel.refresh();
        return instance.control(robot_plugin::symbols::reset) == 0.0f;
    }));
}

} // namespace
} // namespace duet::ui::test
