#pragma once

#include "robot/joints.hpp"
#include "robot/robot_model.hpp"
#include "widgets/control_surface.hpp"

#include <QString>
#include <QStringList>
#include <QWidget>
#include <array>
#include <cstdint>
#include <optional>

QT_BEGIN_NAMESPACE
class QComboBox;
class QLabel;
class QPushButton;
QT_END_NAMESPACE

namespace duet::ui {

class ArmView;
class EmergencyStopButton;

/// The robot co-player: the EMERGENCY STOP button on top (see EmergencyStopButton: Esc engages
/// it from anywhere in the application), the mode selector (simulation / emulator / robot) and a
/// Reset button (pulses the `reset` trigger: clears a fault or a protective stop, retries a lost
/// connection) and Keyboard… (asks for the calibration editor), the arm's status and the lead it
/// requires, the cues that came too late for it and the keys its simulation computed too late
/// for their period (each red when any did), the strokes retimed and the retimes too late to move
/// theirs, the real piano's MIDI output (robot mode: the
/// partner the meter measures; the host offers the ports), the six joint angles, and the arm
/// drawn from them from the side and from above (ArmView).
///
/// Fed from the robot plugin's controls by refresh() (the window's ~30 Hz timer): symbols mode,
/// emergency_stop, reset (inputs), status, lead, late_cues, late_keys, retimes, late_retimes,
/// joint_1 … joint_6
/// (outputs). A port the surface lacks shows "–" and its widget is disabled.
class RobotPanel : public QWidget {
    Q_OBJECT
public:
    /// `model` is the arm drawn (resources/robot/ur5.urdf).
    explicit RobotPanel(const robot::RobotModel& model, QWidget* parent = nullptr);

    /// The robot plugin (nullptr: none). The surface must outlive the panel or be replaced first.
    void set_surface(ControlSurface* robot);

    /// The status output's text: the port's scale point label when the surface has one, else the
    /// robot plugin's names ("Starting", "Running", … "Fault"), else the number.
    QString status_text(float value) const;

    EmergencyStopButton* stop_button() const { return stop_; }
    QComboBox* mode_box() const { return mode_; }
    QPushButton* reset_button() const { return reset_; }
    /// "Keyboard…": emits calibrate_requested() (the window opens the calibration editor).
    QPushButton* calibrate_button() const { return calibrate_; }
    QLabel* status_label() const { return status_; }
    QLabel* lead_label() const { return lead_; }
    QLabel* late_cues_label() const { return late_; }
    QLabel* late_keys_label() const { return late_keys_; }
    QLabel* retimes_label() const { return retimes_; }
    /// The MIDI outputs offered as the real piano's (robot mode: what the meter measures), and
    /// the one the session names (shown even when absent).
    void set_piano_ports(const QStringList& ports, const QString& current);
    QComboBox* piano_box() const { return piano_; }
    QLabel* joint_label(int joint) const { return joints_[std::size_t(joint)]; }
    ArmView* arm_view() const { return arm_; }

public slots:
    void refresh();

signals:
    /// The user asked to edit the keyboard calibration.
    void calibrate_requested();
    /// The user chose the real piano's MIDI output (empty: none).
    void piano_port_chosen(const QString& port);

private:
    using Port = std::optional<std::uint32_t>;
    Port port(const char* symbol) const;
    void pulse_reset();

    ControlSurface* surface_ = nullptr;
    Port mode_port_, reset_port_, status_port_, lead_port_, late_port_, late_keys_port_,
        retimes_port_, late_retimes_port_;
    std::array<Port, robot::kJointCount> joint_ports_{};
    bool reset_pending_ = false;
    std::optional<float> shown_status_;

    EmergencyStopButton* stop_ = nullptr;
    QComboBox* mode_ = nullptr;
    QPushButton* reset_ = nullptr;
    QPushButton* calibrate_ = nullptr;
    QLabel* status_ = nullptr;
    QLabel* lead_ = nullptr;
    QLabel* late_ = nullptr;
    QLabel* late_keys_ = nullptr;
    QLabel* retimes_ = nullptr;
    QComboBox* piano_ = nullptr;
    std::array<QLabel*, robot::kJointCount> joints_{};
    ArmView* arm_ = nullptr;
};

} // namespace duet::ui
