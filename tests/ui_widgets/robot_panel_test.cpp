// The arm drawn from its joint angles lands where core's kinematics says, and RobotPanel and its
// emergency stop drive the robot plugin's controls (a fake surface over its real ports).
#include "fake_surface.hpp"
#include "plugin_descriptions.hpp"
#include "robot/keyboard_geometry.hpp"
#include "robot/kinematics.hpp"
#include "robot_uris.hpp"
#include "snapshot.hpp"
#include "support/paths.hpp"
#include "widgets/arm_view.hpp"
#include "widgets/emergency_stop_button.hpp"
#include "widgets/robot_panel.hpp"

#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QTest>
#include <array>

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

namespace robot_plugin = duet::plugins::robot;

robot::RobotModel ur5() {
    return robot::RobotModel::from_file(duet::test::resource("robot/ur5.urdf"));
}

/// Three poses: the keyboard calibration pose, all zeros (stretched out), and a twisted one.
std::array<robot::Joints, 3> poses() {
    robot::Joints twisted;
    twisted << 0.7, -1.2, 1.4, -2.0, 0.9, -0.5;
    return {robot::default_reference_pose(), robot::Joints::Zero(), twisted};
}

TEST(ArmView, DrawsTheHandWhereKinematicsPutsIt) {
    const robot::RobotModel model = ur5();
    robot::Kinematics kinematics(model);
    ArmView view(model);
    view.resize(600, 300);
    int index = 0;
    for (const robot::Joints& q : poses()) {
        view.set_joints(q);
        const Eigen::Vector3d hand = kinematics.hand(q).translation();
        EXPECT_LT((view.points().back() - hand).norm(), 1e-9);
        const QImage image = save_snapshot(view, "arm_view_" + std::to_string(index++), {600, 300});
        // The hand's dot is drawn at the hand's place in both views.
        for (const QPointF at : {view.side_point(hand), view.top_point(hand)}) {
            ASSERT_TRUE(image.rect().contains(at.toPoint()));
            EXPECT_EQ(image.pixelColor(at.toPoint()), ArmView::kHandColour)
                << at.x() << ", " << at.y();
        }
        // The base is drawn at the views' centres, the side view's z up.
        EXPECT_EQ(view.side_point(Eigen::Vector3d::Zero()), view.side_view().center());
        EXPECT_LT(view.side_point(Eigen::Vector3d(0, 0, 0.5)).y(), view.side_view().center().y());
    }
}

class RobotPanelTest : public ::testing::Test {
protected:
    FakeSurface robot{controls_of(robot_uri), "Duet Robot"};
    RobotPanel panel{ur5()};

    void SetUp() override { panel.set_surface(&robot); }
};

TEST_F(RobotPanelTest, ShowsStatusLeadAndJoints) {
    robot.write(robot_plugin::symbols::status, robot_plugin::statuses::running);
    robot.write(robot_plugin::symbols::lead, 0.3126f);
    const robot::Joints q = robot::default_reference_pose();
    const char* joints[] = {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"};
    for (int j = 0; j < 6; ++j)
        robot.write(joints[j], float(q(j)));
    panel.refresh();
    EXPECT_EQ(panel.status_label()->text(), "Running");
    EXPECT_EQ(panel.lead_label()->text(), "0.313 s");
    EXPECT_EQ(panel.joint_label(1)->text(), "-108.9°"); // -1.9 rad
    // The arm drawn is the arm at the plugin's joint angles.
    robot::Kinematics kinematics(ur5());
    const Eigen::Vector3d hand = kinematics.hand(q.cast<float>().cast<double>()).translation();
    EXPECT_LT((panel.arm_view()->points().back() - hand).norm(), 1e-6);
    save_snapshot(panel, "robot_panel", {560, 620});

    const std::pair<float, const char*> statuses[] = {
        {robot_plugin::statuses::starting, "Starting"},
        {robot_plugin::statuses::connecting, "Connecting"},
        {robot_plugin::statuses::reconnecting, "Reconnecting"},
        {robot_plugin::statuses::disconnected, "Disconnected"},
        {robot_plugin::statuses::protective_stop, "Protective stop"},
        {robot_plugin::statuses::emergency_stop, "Emergency stop"},
        {robot_plugin::statuses::fault, "Fault"}};
    for (const auto& [value, text] : statuses) {
        robot.write(robot_plugin::symbols::status, value);
        panel.refresh();
        EXPECT_EQ(panel.status_label()->text(), text);
    }
}

// Cues that came too late for the arm are shown, in red once there is one.
TEST_F(RobotPanelTest, ShowsTheLateCues) {
    robot.write(robot_plugin::symbols::late_cues, 0.0f);
    panel.refresh();
    EXPECT_EQ(panel.late_cues_label()->text(), "0");
    EXPECT_TRUE(panel.late_cues_label()->styleSheet().isEmpty());
    robot.write(robot_plugin::symbols::late_cues, 3.0f);
    panel.refresh();
    EXPECT_EQ(panel.late_cues_label()->text(), "3");
    EXPECT_TRUE(panel.late_cues_label()->styleSheet().contains("color"));
}

// Keys the simulated arm computed too late for their period are shown, in red once there is one.
TEST_F(RobotPanelTest, ShowsTheLateKeys) {
    robot.write(robot_plugin::symbols::late_keys, 0.0f);
    panel.refresh();
    EXPECT_EQ(panel.late_keys_label()->text(), "0");
    EXPECT_TRUE(panel.late_keys_label()->styleSheet().isEmpty());
    robot.write(robot_plugin::symbols::late_keys, 2.0f);
    panel.refresh();
    EXPECT_EQ(panel.late_keys_label()->text(), "2");
    EXPECT_TRUE(panel.late_keys_label()->styleSheet().contains("color"));
}

// The strokes the arm moved to a retimed time, and the retimes too late for theirs.
TEST_F(RobotPanelTest, ShowsTheRetimes) {
    robot.write(robot_plugin::symbols::retimes, 12.0f);
    robot.write(robot_plugin::symbols::late_retimes, 3.0f);
    panel.refresh();
    EXPECT_EQ(panel.retimes_label()->text(), "12 moved, 3 too late");
    robot.write(robot_plugin::symbols::retimes, 13.0f);
    panel.refresh();
    EXPECT_EQ(panel.retimes_label()->text(), "13 moved, 3 too late");
}

// The host offers the MIDI outputs a real piano may be on; the one the session names stays
// offered when it is absent, and a choice is reported.
TEST_F(RobotPanelTest, OffersThePianosMidiOutput) {
    panel.set_piano_ports({"Piano:midi_out", "USB MIDI:capture_1"}, "Gone:out");
    QComboBox* piano = panel.piano_box();
    ASSERT_EQ(piano->count(), 4);
    EXPECT_EQ(piano->itemText(0), "(none)");
    EXPECT_EQ(piano->currentText(), "Gone:out (absent)");
    QString chosen = "unset";
    QObject::connect(&panel, &RobotPanel::piano_port_chosen,
                     [&](const QString& port) { chosen = port; });
    piano->setCurrentIndex(1);
    emit piano->activated(1);
    EXPECT_EQ(chosen, "Piano:midi_out");
    emit piano->activated(0);
    EXPECT_EQ(chosen, "");
}

TEST_F(RobotPanelTest, TheModeSelectorSetsTheMode) {
    QComboBox* mode = panel.mode_box();
    ASSERT_EQ(mode->count(), 3);
    EXPECT_EQ(mode->itemText(0), "Simulation");
    EXPECT_EQ(mode->itemText(2), "Robot");
    mode->setCurrentIndex(1);
    emit mode->activated(1);
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::mode), robot_plugin::modes::emulator);
    robot.write(robot_plugin::symbols::mode, robot_plugin::modes::robot);
    panel.refresh();
    EXPECT_EQ(mode->currentText(), "Robot");
}

TEST_F(RobotPanelTest, ResetPulsesTheTrigger) {
    robot.applied = false;
    panel.reset_button()->click();
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::reset), 1.0f);
    panel.refresh();
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::reset), 1.0f);
    robot.applied = true;
    panel.refresh();
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::reset), 0.0f);
    ASSERT_EQ(robot.sets.size(), 2u);
}

TEST_F(RobotPanelTest, TheEmergencyStopButtonTogglesTheStop) {
    EmergencyStopButton* stop = panel.stop_button();
    ASSERT_TRUE(stop->isEnabled());
    EXPECT_FALSE(stop->engaged());
    stop->click();
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::emergency_stop), 1.0f);
    EXPECT_TRUE(stop->engaged());
    stop->click();
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::emergency_stop), 0.0f);
    EXPECT_FALSE(stop->engaged());

    // Engaged elsewhere (the rack strip, a session): the button follows.
    robot.write(robot_plugin::symbols::emergency_stop, 1.0f);
    panel.refresh();
    EXPECT_TRUE(stop->engaged());
}

TEST_F(RobotPanelTest, EscapeEngagesTheStopFromAnywhereInTheApplication) {
    EmergencyStopButton* stop = panel.stop_button();
    EXPECT_EQ(stop->shortcut()->key(), QKeySequence(Qt::Key_Escape));
    EXPECT_EQ(stop->shortcut()->context(), Qt::ApplicationShortcut);

    // Another top-level window of the application has the focus.
    panel.show();
    QWidget other;
    other.show();
    other.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&other));
    QTest::keyClick(&other, Qt::Key_Escape);
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::emergency_stop), 1.0f);
    EXPECT_TRUE(stop->engaged());
    // Esc again keeps it engaged; releasing takes the button.
    QTest::keyClick(&other, Qt::Key_Escape);
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::emergency_stop), 1.0f);
    stop->click();
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::emergency_stop), 0.0f);
}

TEST(EmergencyStopButton, TwoButtonsBothAnswerEscape) {
    FakeSurface robot(controls_of(robot_uri));
    QWidget window;
    auto* toolbar_stop = new EmergencyStopButton(&window);
    auto* panel_stop = new EmergencyStopButton(&window);
    toolbar_stop->set_surface(&robot);
    panel_stop->set_surface(&robot);
    window.show();
    window.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
    QTest::keyClick(&window, Qt::Key_Escape);
    EXPECT_FLOAT_EQ(robot.value(robot_plugin::symbols::emergency_stop), 1.0f);
    toolbar_stop->refresh();
    panel_stop->refresh();
    EXPECT_TRUE(toolbar_stop->engaged());
    EXPECT_TRUE(panel_stop->engaged());
}

TEST(EmergencyStopButton, IsDisabledWithoutARobot) {
    EmergencyStopButton stop;
    EXPECT_FALSE(stop.isEnabled());
    stop.engage();
    EXPECT_FALSE(stop.engaged());
    FakeSurface meter(controls_of(meter_uri)); // no emergency_stop port
    stop.set_surface(&meter);
    EXPECT_FALSE(stop.isEnabled());
}

TEST(EmergencyStopButton, ARefusedStopIsReported) {
    FakeSurface robot(controls_of(robot_uri));
    EmergencyStopButton stop;
    stop.set_surface(&robot);
    int refusals = 0;
    QObject::connect(&stop, &EmergencyStopButton::refused, [&] { ++refusals; });
    robot.refuse = true;
    stop.engage();
    EXPECT_EQ(refusals, 1);
    EXPECT_FALSE(stop.engaged());
}

} // namespace
} // namespace duet::ui::test
