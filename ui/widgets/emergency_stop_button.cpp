#include "widgets/emergency_stop_button.hpp"

#include "robot.lv2/robot_uris.hpp"

#include <QFont>
#include <QShortcut>

namespace duet::ui {

namespace {

constexpr const char* kEmergencyStop = plugins::robot::symbols::emergency_stop;

} // namespace

QKeySequence EmergencyStopButton::shortcut_key() {
    return QKeySequence(Qt::Key_Escape);
}

EmergencyStopButton::EmergencyStopButton(QWidget* parent) : QPushButton(parent) {
    setObjectName(QStringLiteral("emergency_stop"));
    setCheckable(true);
    setMinimumHeight(56);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    QFont bold = font();
    bold.setBold(true);
    bold.setPixelSize(18);
    setFont(bold);
    setFocusPolicy(Qt::NoFocus); // Space must not release it by accident

    shortcut_ = new QShortcut(shortcut_key(), this);
    shortcut_->setContext(Qt::ApplicationShortcut);
    shortcut_->setAutoRepeat(false);
    connect(shortcut_, &QShortcut::activated, this, &EmergencyStopButton::engage);
    // Two buttons in one application (a toolbar's and the robot panel's) make Esc ambiguous: Qt
    // then gives it to one of them as activatedAmbiguously, which must stop the arm just the same.
    connect(shortcut_, &QShortcut::activatedAmbiguously, this, &EmergencyStopButton::engage);
    // A click toggles: `clicked` carries the new checked state.
    connect(this, &QPushButton::clicked, this, [this](bool on) { send(on); });
    show_state(false);
    setEnabled(false);
}

void EmergencyStopButton::set_surface(ControlSurface* robot) {
    surface_ = robot;
    port_.reset();
    if (surface_ != nullptr)
        if (const ControlPort* port = surface_->find(kEmergencyStop); port && port->is_input())
            port_ = port->index;
    setEnabled(port_.has_value());
    refresh();
}

void EmergencyStopButton::engage() {
    send(true);
}

void EmergencyStopButton::release() {
    send(false);
}

void EmergencyStopButton::send(bool on) {
    if (!port_) {
        show_state(false);
        return;
    }
    if (!surface_->set_control(*port_, on ? 1.0f : 0.0f)) {
        emit refused();
        refresh();
        return;
    }
    show_state(on);
}

void EmergencyStopButton::refresh() {
    show_state(port_ && surface_->control(*port_) > 0.5f);
}

void EmergencyStopButton::show_state(bool on) {
    setChecked(on);
    if (styled_ == on)
        return; // restyling 30 times a second would be wasted work
    styled_ = on;
    setText(on ? tr("STOPPED — click to release") : tr("EMERGENCY STOP  (Esc)"));
    setStyleSheet(on ? QStringLiteral("QPushButton { background: #7a0000; color: white; "
                                      "border: 3px solid #ffcc00; border-radius: 6px; }")
                     : QStringLiteral("QPushButton { background: #d62728; color: white; "
                                      "border: 3px solid #7a0000; border-radius: 6px; }"));
}

} // namespace duet::ui
