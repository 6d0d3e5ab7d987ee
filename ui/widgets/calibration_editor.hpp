#pragma once

#include "robot/joints.hpp"
#include "robot/keyboard_geometry.hpp"

#include <QDialog>
#include <QString>
#include <array>
#include <functional>
#include <optional>

QT_BEGIN_NAMESPACE
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
QT_END_NAMESPACE

namespace duet::ui {

/// The keyboard calibration editor: everything a keyboard file holds (robot::KeyboardCalibration)
/// as fields — the keys' geometry in millimetres, the reference chord with the MIDI note under
/// the little finger and the arm's six joint angles (degrees) with the fingertips resting on it,
/// and where each of the seven chords is played (white keys from the reference root) — with
/// Load…/Save… for keyboard files and a button that takes the arm's current pose as the
/// reference (jog the arm onto the chord, then press it).
///
/// The calibration's problem (robot::KeyboardCalibration::problem) is shown as it is typed, and
/// OK is enabled only without one: what calibration() returns after OK is always usable.
class CalibrationEditor : public QDialog {
    Q_OBJECT
public:
    explicit CalibrationEditor(const robot::KeyboardCalibration& calibration,
                               QWidget* parent = nullptr);

    /// The calibration the fields describe.
    robot::KeyboardCalibration calibration() const;
    /// Shows `calibration` in the fields.
    void show_calibration(const robot::KeyboardCalibration& calibration);
    /// Where "Use the arm's pose" reads the joint angles (rad); without one, or when it returns
    /// nullopt, the button is disabled / does nothing.
    void set_pose_source(std::function<std::optional<robot::Joints>()> source);
    /// The problem shown; empty when the calibration is usable.
    QString problem() const;

    /// Loads a keyboard file into the fields / saves the fields to one; an empty string or the
    /// error (the file's name and what is wrong).
    QString load_file(const QString& path);
    QString save_file(const QString& path) const;

    QDoubleSpinBox* white_key_width() const { return geometry_[0]; }
    QDoubleSpinBox* key_dip() const { return geometry_[1]; }
    QDoubleSpinBox* key_depth() const { return geometry_[2]; }
    QDoubleSpinBox* sounding_depth() const { return geometry_[3]; }
    QComboBox* reference_chord() const { return chord_; }
    QSpinBox* reference_root() const { return root_; }
    QDoubleSpinBox* joint(int j) const { return joints_[std::size_t(j)]; }
    QSpinBox* chord_root(int chord) const { return roots_[std::size_t(chord)]; }
    QPushButton* use_pose_button() const { return use_pose_; }
    QPushButton* ok_button() const { return ok_; }
    QLabel* problem_label() const { return problem_; }

private:
    void check();
    /// `box`'s value divided by `scale`, or `original` when the box still shows it.
    static double read(const QDoubleSpinBox* box, double original, double scale);

    std::array<QDoubleSpinBox*, 4> geometry_{};
    QComboBox* chord_ = nullptr;
    QSpinBox* root_ = nullptr;
    std::array<QDoubleSpinBox*, robot::kJointCount> joints_{};
    std::array<QSpinBox*, 7> roots_{};
    QPushButton* use_pose_ = nullptr;
    QPushButton* ok_ = nullptr;
    QLabel* problem_ = nullptr;
    std::function<std::optional<robot::Joints>()> pose_source_;
    /// The calibration last shown: a field left as it was shown gives back its exact value,
    /// not the value rounded to the field's decimals.
    robot::KeyboardCalibration shown_;
};

} // namespace duet::ui
