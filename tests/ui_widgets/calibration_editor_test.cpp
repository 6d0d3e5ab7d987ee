// The keyboard calibration editor: the fields show a calibration and give it back exactly, an
// unusable one disables OK with the reason, the arm's pose can be taken, and keyboard files load
// and save.
#include "robot/keyboard_file.hpp"
#include "widgets/calibration_editor.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTemporaryDir>
#include <fstream>

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

TEST(CalibrationEditor, GivesBackTheCalibrationItShowsExactly) {
    robot::KeyboardCalibration c;
    c.reference_pose << 0.1234567, -1.9, 1.9, -1.57, -1.5708, 0.0;
    c.geometry.white_key_width = 0.0236;
    const CalibrationEditor editor(c);
    EXPECT_DOUBLE_EQ(editor.white_key_width()->value(), 23.6);
    EXPECT_NEAR(editor.joint(0)->value(), 7.07, 0.005); // 0.1234567 rad in degrees, 2 decimals
    EXPECT_EQ(editor.reference_chord()->currentText(), QStringLiteral("C"));
    EXPECT_EQ(editor.reference_root()->value(), 60);
    EXPECT_EQ(editor.chord_root(4)->value(), -3); // G, three white keys below C
    // Untouched fields give the exact values back, not their rounded display.
    EXPECT_EQ(robot::serialize_keyboard(editor.calibration()), robot::serialize_keyboard(c));
    EXPECT_TRUE(editor.problem().isEmpty());
    EXPECT_TRUE(editor.ok_button()->isEnabled());
}

TEST(CalibrationEditor, AnUnusableCalibrationDisablesOkAndSaysWhy) {
    CalibrationEditor editor{robot::KeyboardCalibration{}};
    editor.white_key_width()->setValue(5.0); // 5 mm: no piano has keys that narrow
    EXPECT_FALSE(editor.ok_button()->isEnabled());
    EXPECT_FALSE(editor.problem().isEmpty());
    EXPECT_EQ(editor.problem_label()->text(), editor.problem());
    editor.white_key_width()->setValue(23.5);
    EXPECT_TRUE(editor.ok_button()->isEnabled());
    // A root that is not the reference chord's: D (62) under a C chord.
    editor.reference_root()->setValue(62);
    EXPECT_FALSE(editor.ok_button()->isEnabled());
    editor.reference_root()->setValue(72); // C5 is a C
    EXPECT_TRUE(editor.ok_button()->isEnabled());
    EXPECT_EQ(editor.calibration().reference_root_note, 72);
    EXPECT_DOUBLE_EQ(editor.calibration().geometry.white_key_width, 0.0235);
}

TEST(CalibrationEditor, TakesTheArmsPoseAsTheReference) {
    CalibrationEditor editor{robot::KeyboardCalibration{}};
    EXPECT_FALSE(editor.use_pose_button()->isEnabled()) << "no arm to read";
    robot::Joints q;
    q << 0.5, -1.0, 1.5, -2.0, -1.5, 0.25;
    editor.set_pose_source([q] { return std::optional<robot::Joints>(q); });
    ASSERT_TRUE(editor.use_pose_button()->isEnabled());
    editor.use_pose_button()->click();
    const robot::Joints taken = editor.calibration().reference_pose;
    for (int j = 0; j < robot::kJointCount; ++j)
        EXPECT_NEAR(taken[j], q[j], 1e-4) << "joint " << j; // to the field's 0.01°
}

TEST(CalibrationEditor, KeyboardFilesLoadAndSave) {
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("keyboard.json"));
    robot::KeyboardCalibration c;
    c.geometry.key_depth = 0.14;
    c.chord_roots[3] = -4; // F an octave lower, below C
    CalibrationEditor editor(c);
    ASSERT_EQ(editor.save_file(file).toStdString(), "");
    CalibrationEditor other{robot::KeyboardCalibration{}};
    ASSERT_EQ(other.load_file(file).toStdString(), "");
    EXPECT_EQ(robot::serialize_keyboard(other.calibration()), robot::serialize_keyboard(c));

    const QString broken = dir.filePath(QStringLiteral("broken.json"));
    std::ofstream(broken.toStdString()) << R"({"format": "duet-keyboard", "version": 1})";
    const QString error = other.load_file(broken);
    EXPECT_TRUE(error.contains(QStringLiteral("broken.json"))) << error.toStdString();
    EXPECT_EQ(robot::serialize_keyboard(other.calibration()), robot::serialize_keyboard(c))
        << "a file that does not load leaves the fields as they were";
}

} // namespace
} // namespace duet::ui::test
