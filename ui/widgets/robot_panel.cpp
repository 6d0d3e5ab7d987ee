#include "widgets/robot_panel.hpp"

#include "robot.lv2/robot_uris.hpp"
#include "widgets/arm_view.hpp"
#include "widgets/emergency_stop_button.hpp"

#include <QComboBox>
#include <QFont>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace duet::ui {

namespace {

// The robot plugin's port symbols (its vocabulary).
constexpr const char* kMode = plugins::robot::symbols::mode;
constexpr const char* kReset = plugins::robot::symbols::reset;
constexpr const char* kStatus = plugins::robot::symbols::status;
constexpr const char* kLead = plugins::robot::symbols::lead;
constexpr const char* kLateCues = plugins::robot::symbols::late_cues;
constexpr const char* kLateKeys = plugins::robot::symbols::late_keys;
constexpr const char* kRetimes = plugins::robot::symbols::retimes;
constexpr const char* kLateRetimes = plugins::robot::symbols::late_retimes;
constexpr std::array<const char*, robot::kJointCount> kJoints = {"joint_1", "joint_2", "joint_3",
                                                                 "joint_4", "joint_5", "joint_6"};
/// Names of the status values 0 … 7, when the port has no scale points.
constexpr std::array<const char*, 8> kStatusNames = {
    "Starting",     "Running",         "Connecting",     "Reconnecting",
    "Disconnected", "Protective stop", "Emergency stop", "Fault"};
/// The modes, when the port has no scale points.
constexpr std::array<const char*, 3> kModeNames = {"Simulation", "Emulator", "Robot"};

/// Green while running, amber while (re)connecting or starting, red when stopped or faulty.
QString status_colour(float status) {
    const long s = std::lround(status);
    if (s == 1)
        return QStringLiteral("#2ca02c");
    if (s == 0 || s == 2 || s == 3)
        return QStringLiteral("#d08c00");
    return QStringLiteral("#d62728");
}

} // namespace

RobotPanel::RobotPanel(const robot::RobotModel& model, QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("RobotPanel"));
    auto* column = new QVBoxLayout(this);

    stop_ = new EmergencyStopButton(this);
    column->addWidget(stop_);

    auto* controls = new QHBoxLayout;
    mode_ = new QComboBox(this);
    mode_->setObjectName(QStringLiteral("mode"));
    reset_ = new QPushButton(tr("Reset"), this);
    reset_->setObjectName(QStringLiteral("reset"));
    reset_->setToolTip(tr("Clear a fault or a protective stop, or retry a lost connection"));
    controls->addWidget(new QLabel(tr("Mode"), this));
    controls->addWidget(mode_, 1);
    controls->addWidget(reset_);
    calibrate_ = new QPushButton(tr("Keyboard…"), this);
    calibrate_->setObjectName(QStringLiteral("calibrate"));
    calibrate_->setToolTip(tr("Edit the keyboard calibration: the keys, the reference chord and "
                              "pose, and where each chord is played"));
    connect(calibrate_, &QPushButton::clicked, this, &RobotPanel::calibrate_requested);
    controls->addWidget(calibrate_);
    column->addLayout(controls);

    auto* readings = new QFormLayout;
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("status"));
    QFont bold = status_->font();
    bold.setBold(true);
    bold.setPixelSize(16);
    status_->setFont(bold);
    lead_ = new QLabel(this);
    lead_->setObjectName(QStringLiteral("lead"));
    late_ = new QLabel(this);
    late_->setObjectName(QStringLiteral("late_cues"));
    late_->setToolTip(tr("Cues that came with less than the required lead: their strokes "
                         "sounded late"));
    late_keys_ = new QLabel(this);
    late_keys_->setObjectName(QStringLiteral("late_keys"));
    late_keys_->setToolTip(tr("Keys the simulated arm computed too late for their audio period "
                              "(a loaded machine): each sounded a period late"));
    retimes_ = new QLabel(this);
    retimes_->setObjectName(QStringLiteral("retimes"));
    retimes_->setToolTip(tr("Strokes whose time the accompanist settled after their chord, as it "
                            "heard the beat, and those that came too late to move (they kept "
                            "their first time)"));
    piano_ = new QComboBox(this);
    piano_->setObjectName(QStringLiteral("piano_port"));
    piano_->setToolTip(tr("In robot mode the real piano sounds: its MIDI output is what the meter "
                          "measures"));
    connect(piano_, &QComboBox::activated, this, [this](int i) {
        if (i >= 0)
            emit piano_port_chosen(piano_->itemData(i).toString());
    });
    readings->addRow(tr("Status"), status_);
    readings->addRow(tr("Required lead"), lead_);
    readings->addRow(tr("Late cues"), late_);
    readings->addRow(tr("Late keys"), late_keys_);
    readings->addRow(tr("Retimes"), retimes_);
    readings->addRow(tr("Piano MIDI out"), piano_);
    column->addLayout(readings);

    auto* angles = new QGridLayout;
    for (int j = 0; j < robot::kJointCount; ++j) {
        auto* label = new QLabel(this);
        label->setObjectName(QString::fromLatin1(kJoints[std::size_t(j)]));
        label->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        angles->addWidget(new QLabel(tr("J%1").arg(j + 1), this), j / 3, 2 * (j % 3));
        angles->addWidget(label, j / 3, 2 * (j % 3) + 1);
        joints_[std::size_t(j)] = label;
    }
    column->addLayout(angles);

    arm_ = new ArmView(model, this);
    column->addWidget(arm_, 1);

    connect(mode_, &QComboBox::activated, this, [this](int i) {
        if (!surface_ || !mode_port_ || i < 0)
            return;
        surface_->set_control(*mode_port_, float(mode_->itemData(i).toDouble()));
        refresh();
    });
    connect(reset_, &QPushButton::clicked, this, &RobotPanel::pulse_reset);
    set_surface(nullptr);
}

RobotPanel::Port RobotPanel::port(const char* symbol) const {
    if (surface_ == nullptr)
        return std::nullopt;
    const ControlPort* p = surface_->find(symbol);
    return p ? Port(p->index) : std::nullopt;
}

void RobotPanel::set_surface(ControlSurface* robot) {
    surface_ = robot;
    mode_port_ = port(kMode);
    reset_port_ = port(kReset);
    status_port_ = port(kStatus);
    lead_port_ = port(kLead);
    late_port_ = port(kLateCues);
    late_keys_port_ = port(kLateKeys);
    retimes_port_ = port(kRetimes);
    late_retimes_port_ = port(kLateRetimes);
    for (std::size_t j = 0; j < joint_ports_.size(); ++j)
        joint_ports_[j] = port(kJoints[j]);
    reset_pending_ = false;
    shown_status_.reset();

    {
        const QSignalBlocker blocker(mode_);
        mode_->clear();
        const ControlPort* mode = surface_ ? surface_->find(kMode) : nullptr;
        if (mode && !mode->scale_points.empty())
            for (const ControlScalePoint& point : mode->scale_points)
                mode_->addItem(QString::fromStdString(point.label), double(point.value));
        else
            for (std::size_t i = 0; i < kModeNames.size(); ++i)
                mode_->addItem(tr(kModeNames[i]), double(i));
    }
    mode_->setEnabled(mode_port_.has_value());
    reset_->setEnabled(reset_port_.has_value());
    stop_->set_surface(robot);
    refresh();
}

QString RobotPanel::status_text(float value) const {
    if (!std::isfinite(value))
        return QStringLiteral("–");
    if (surface_)
        if (const ControlPort* status = surface_->find(kStatus))
            if (const std::string label = status->label_of(value); !label.empty())
                return QString::fromStdString(label);
    const long s = std::lround(value);
    if (s >= 0 && s < long(kStatusNames.size()))
        return tr(kStatusNames[std::size_t(s)]);
    return QString::number(double(value));
}

void RobotPanel::pulse_reset() {
    if (!surface_ || !reset_port_)
        return;
    if (surface_->set_control(*reset_port_, 1.0f))
        reset_pending_ = true;
}

void RobotPanel::refresh() {
    stop_->refresh();
    if (surface_ == nullptr) {
        status_->setText(tr("No robot"));
        status_->setStyleSheet(QString());
        lead_->setText(QStringLiteral("–"));
        late_->setText(QStringLiteral("–"));
        late_keys_->setText(QStringLiteral("–"));
        retimes_->setText(QStringLiteral("–"));
        for (QLabel* label : joints_)
            label->setText(QStringLiteral("–"));
        return;
    }
    // The trigger drops once its rise has reached the plugin (it then ran with it high).
    if (reset_pending_ && surface_->changes_applied()) {
        reset_pending_ = false;
        surface_->set_control(*reset_port_, 0.0f);
    }
    if (mode_port_) {
        const float mode = surface_->control(*mode_port_);
        const int i = mode_->findData(double(mode));
        if (i != mode_->currentIndex()) {
            const QSignalBlocker blocker(mode_);
            mode_->setCurrentIndex(i);
        }
    }
    if (status_port_) {
        const float status = surface_->control(*status_port_);
        if (!shown_status_ || *shown_status_ != status) {
            shown_status_ = status;
            status_->setText(status_text(status));
            status_->setStyleSheet(QStringLiteral("color: %1;").arg(status_colour(status)));
        }
    } else {
        status_->setText(QStringLiteral("–"));
    }
    lead_->setText(lead_port_ ? tr("%1 s").arg(double(surface_->control(*lead_port_)), 0, 'f', 3)
                              : QStringLiteral("–"));
    // A count, red once anything was late.
    const auto show_count = [this](QLabel* label, const Port& port) {
        if (!port) {
            label->setText(QStringLiteral("–"));
            return;
        }
        const float count = surface_->control(*port);
        label->setText(QString::number(double(count), 'f', 0));
        label->setStyleSheet(count > 0.0f ? QStringLiteral("color: #c0392b; font-weight: bold;")
                                          : QString());
    };
    show_count(late_, late_port_);
    show_count(late_keys_, late_keys_port_);
    if (retimes_port_ && late_retimes_port_)
        retimes_->setText(tr("%1 moved, %2 too late")
                              .arg(double(surface_->control(*retimes_port_)), 0, 'f', 0)
                              .arg(double(surface_->control(*late_retimes_port_)), 0, 'f', 0));
    else
        retimes_->setText(QStringLiteral("–"));

    robot::Joints q = robot::Joints::Zero();
    for (std::size_t j = 0; j < joint_ports_.size(); ++j) {
        if (!joint_ports_[j]) {
            joints_[j]->setText(QStringLiteral("–"));
            continue;
        }
        const float angle = surface_->control(*joint_ports_[j]);
        q(Eigen::Index(j)) = std::isfinite(angle) ? double(angle) : 0.0;
        joints_[j]->setText(
            QStringLiteral("%1°").arg(double(angle) * 180.0 / std::numbers::pi, 0, 'f', 1));
    }
    arm_->set_joints(q);
}

void RobotPanel::set_piano_ports(const QStringList& ports, const QString& current) {
    const QSignalBlocker blocker(piano_);
    piano_->clear();
    piano_->addItem(tr("(none)"), QString());
    for (const QString& p : ports)
        piano_->addItem(p, p);
    if (!current.isEmpty() && piano_->findData(current) < 0)
        piano_->addItem(tr("%1 (absent)").arg(current), current);
    piano_->setCurrentIndex(std::max(0, piano_->findData(current)));
}

} // namespace duet::ui
