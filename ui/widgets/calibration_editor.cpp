#include "widgets/calibration_editor.hpp"

#include "music/chord.hpp"
#include "robot/keyboard_file.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <numbers>

namespace duet::ui {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr std::array<const char*, robot::kJointCount> kJointNames = {
    "Base", "Shoulder", "Elbow", "Wrist 1", "Wrist 2", "Wrist 3"};

QDoubleSpinBox* millimetres(double maximum) {
    auto* box = new QDoubleSpinBox;
    box->setRange(0.0, maximum);
    box->setDecimals(2);
    box->setSingleStep(0.1);
    box->setSuffix(QStringLiteral(" mm"));
    return box;
}

QString chord_label(int i) {
    return QString::fromUtf8(music::name(music::kAllChords[std::size_t(i)]).data());
}

} // namespace

CalibrationEditor::CalibrationEditor(const robot::KeyboardCalibration& calibration, QWidget* parent)
    : QDialog(parent) {
    setWindowTitle(tr("Keyboard calibration"));

    auto* keys = new QGroupBox(tr("Keys"));
    auto* keys_form = new QFormLayout(keys);
    geometry_ = {millimetres(60.0), millimetres(40.0), millimetres(300.0), millimetres(40.0)};
    keys_form->addRow(tr("White key width"), geometry_[0]);
    keys_form->addRow(tr("Key dip (top above bottom)"), geometry_[1]);
    keys_form->addRow(tr("Key depth (playing surface)"), geometry_[2]);
    keys_form->addRow(tr("Sounding depth"), geometry_[3]);

    auto* reference = new QGroupBox(tr("Reference: the fingertips resting on this chord"));
    auto* reference_layout = new QGridLayout(reference);
    chord_ = new QComboBox;
    for (int i = 0; i < music::kChordCount; ++i)
        chord_->addItem(chord_label(i));
    root_ = new QSpinBox;
    root_->setRange(0, 127);
    root_->setPrefix(tr("MIDI "));
    reference_layout->addWidget(new QLabel(tr("Chord")), 0, 0);
    reference_layout->addWidget(chord_, 0, 1);
    reference_layout->addWidget(new QLabel(tr("Root (little finger)")), 0, 2);
    reference_layout->addWidget(root_, 0, 3);
    for (int j = 0; j < robot::kJointCount; ++j) {
        auto* box = new QDoubleSpinBox;
        box->setRange(-360.0, 360.0);
        box->setDecimals(2);
        box->setSuffix(QStringLiteral("°"));
        joints_[std::size_t(j)] = box;
        reference_layout->addWidget(new QLabel(tr(kJointNames[std::size_t(j)])), 1 + j / 2,
                                    2 * (j % 2));
        reference_layout->addWidget(box, 1 + j / 2, 2 * (j % 2) + 1);
    }
    use_pose_ = new QPushButton(tr("Use the arm's pose"));
    use_pose_->setToolTip(tr("Take the arm's current joint angles as the reference pose"));
    use_pose_->setEnabled(false);
    reference_layout->addWidget(use_pose_, 4, 0, 1, 4);

    auto* placement = new QGroupBox(tr("Where each chord is played (white keys from the root)"));
    auto* placement_layout = new QGridLayout(placement);
    for (int i = 0; i < music::kChordCount; ++i) {
        auto* box = new QSpinBox;
        box->setRange(-14, 14);
        roots_[std::size_t(i)] = box;
        placement_layout->addWidget(new QLabel(chord_label(i)), 0, i, Qt::AlignHCenter);
        placement_layout->addWidget(box, 1, i);
    }

    problem_ = new QLabel;
    problem_->setWordWrap(true);
    problem_->setStyleSheet(QStringLiteral("color: #b00020"));

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    ok_ = buttons->button(QDialogButtonBox::Ok);
    auto* load = buttons->addButton(tr("Load…"), QDialogButtonBox::ActionRole);
    auto* save = buttons->addButton(tr("Save…"), QDialogButtonBox::ActionRole);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(load, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Load a keyboard file"),
                                                          QString(), tr("Keyboard files (*.json)"));
        if (!file.isEmpty())
            if (const QString error = load_file(file); !error.isEmpty())
                problem_->setText(error);
    });
    connect(save, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getSaveFileName(this, tr("Save the keyboard file"),
                                                          QString(), tr("Keyboard files (*.json)"));
        if (!file.isEmpty())
            if (const QString error = save_file(file); !error.isEmpty())
                problem_->setText(error);
    });
    connect(use_pose_, &QPushButton::clicked, this, [this] {
        if (!pose_source_)
            return;
        if (const std::optional<robot::Joints> q = pose_source_()) {
            for (int j = 0; j < robot::kJointCount; ++j)
                joints_[std::size_t(j)]->setValue((*q)[j] * kDegrees);
        }
    });

    auto* layout = new QVBoxLayout(this);
    layout->addWidget(keys);
    layout->addWidget(reference);
    layout->addWidget(placement);
    layout->addWidget(problem_);
    layout->addWidget(buttons);

    show_calibration(calibration);
    for (QDoubleSpinBox* box : geometry_)
        connect(box, &QDoubleSpinBox::valueChanged, this, &CalibrationEditor::check);
    for (QDoubleSpinBox* box : joints_)
        connect(box, &QDoubleSpinBox::valueChanged, this, &CalibrationEditor::check);
    for (QSpinBox* box : roots_)
        connect(box, &QSpinBox::valueChanged, this, &CalibrationEditor::check);
    connect(root_, &QSpinBox::valueChanged, this, &CalibrationEditor::check);
    connect(chord_, &QComboBox::currentIndexChanged, this, &CalibrationEditor::check);
    check();
}

double CalibrationEditor::read(const QDoubleSpinBox* box, double original, double scale) {
    const double step = std::pow(10.0, -box->decimals());
    const double shown = std::round(original * scale / step) * step;
    return std::abs(box->value() - shown) < 0.5 * step ? original : box->value() / scale;
}

void CalibrationEditor::show_calibration(const robot::KeyboardCalibration& c) {
    shown_ = c;
    const std::array<double, 4> geometry = {c.geometry.white_key_width, c.geometry.key_top_height,
                                            c.geometry.key_depth, c.geometry.sounding_depth};
    for (std::size_t i = 0; i < geometry.size(); ++i)
        geometry_[i]->setValue(geometry[i] * 1000.0);
    chord_->setCurrentIndex(music::index(c.reference_chord));
    root_->setValue(c.reference_root_note);
    for (int j = 0; j < robot::kJointCount; ++j)
        joints_[std::size_t(j)]->setValue(c.reference_pose[j] * kDegrees);
    for (std::size_t i = 0; i < roots_.size(); ++i)
        roots_[i]->setValue(c.chord_roots[i]);
    check();
}

robot::KeyboardCalibration CalibrationEditor::calibration() const {
    robot::KeyboardCalibration c;
    const robot::KeyboardGeometry& g = shown_.geometry;
    c.geometry.white_key_width = read(geometry_[0], g.white_key_width, 1000.0);
    c.geometry.key_top_height = read(geometry_[1], g.key_top_height, 1000.0);
    c.geometry.key_depth = read(geometry_[2], g.key_depth, 1000.0);
    c.geometry.sounding_depth = read(geometry_[3], g.sounding_depth, 1000.0);
    c.reference_chord = music::kAllChords[std::size_t(std::max(0, chord_->currentIndex()))];
    c.reference_root_note = root_->value();
    for (int j = 0; j < robot::kJointCount; ++j)
        c.reference_pose[j] = read(joints_[std::size_t(j)], shown_.reference_pose[j], kDegrees);
    for (std::size_t i = 0; i < roots_.size(); ++i)
        c.chord_roots[i] = roots_[i]->value();
    return c;
}

void CalibrationEditor::set_pose_source(std::function<std::optional<robot::Joints>()> source) {
    pose_source_ = std::move(source);
    use_pose_->setEnabled(static_cast<bool>(pose_source_));
}

QString CalibrationEditor::problem() const {
    const std::optional<std::string> p = calibration().problem();
    return p ? QString::fromStdString(*p) : QString();
}

void CalibrationEditor::check() {
    if (ok_ == nullptr)
        return;
    const QString p = problem();
    problem_->setText(p);
    ok_->setEnabled(p.isEmpty());
}

QString CalibrationEditor::load_file(const QString& path) {
    try {
        show_calibration(robot::read_keyboard_file(path.toStdString()));
        return {};
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
}

QString CalibrationEditor::save_file(const QString& path) const {
    try {
        robot::write_keyboard_file(path.toStdString(), calibration());
        return {};
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
}

} // namespace duet::ui
