#include "window/player_dialog.hpp"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace duet::window {

PlayerDialog::PlayerDialog(const engine::PlayerSettings& settings, QWidget* parent)
    : QDialog(parent), given_(settings) {
    setWindowTitle(tr("Player"));
    enabled_ = new QCheckBox(tr("The built-in player plays the melody (a stand-in human)"));
    enabled_->setChecked(settings.enabled);
    melody_ = new QLineEdit(QString::fromStdString(settings.melody));
    melody_->setPlaceholderText(tr("a MIDI file or a Duet score"));
    auto* browse = new QPushButton(tr("Browse…"));
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString file =
            QFileDialog::getOpenFileName(this, tr("Choose the melody"), melody_->text(),
                                         tr("Melodies (*.mid *.midi *.txt);;All files (*)"));
        if (!file.isEmpty())
            melody_->setText(file);
    });
    auto* melody_row = new QHBoxLayout;
    melody_row->addWidget(melody_, 1);
    melody_row->addWidget(browse);

    drift_ = new QDoubleSpinBox;
    drift_->setRange(0.0, 50.0);
    drift_->setSuffix(QStringLiteral(" %"));
    drift_->setValue(settings.drift * 100.0);
    period_ = new QDoubleSpinBox;
    period_->setRange(1.0, 64.0);
    period_->setSuffix(tr(" bars"));
    period_->setValue(settings.drift_period_bars);
    jitter_ = new QDoubleSpinBox;
    jitter_->setRange(0.0, 100.0);
    jitter_->setDecimals(1);
    jitter_->setSuffix(QStringLiteral(" ms"));
    jitter_->setValue(settings.jitter * 1000.0);
    seed_ = new QSpinBox;
    seed_->setRange(0, 1 << 30);
    seed_->setValue(static_cast<int>(settings.seed));
    change_at_ = new QDoubleSpinBox;
    change_at_->setRange(0.0, 9999.0);
    change_at_->setDecimals(1);
    change_at_->setSingleStep(0.5);
    change_at_->setPrefix(tr("bar "));
    change_at_->setSpecialValueText(tr("never"));
    change_at_->setValue(settings.accelerate_at_bar >= 1.0 ? settings.accelerate_at_bar : 0.0);
    change_by_ = new QDoubleSpinBox;
    change_by_->setRange(-80.0, 200.0); // the humanizer takes a change above -90 %
    change_by_->setSuffix(QStringLiteral(" %"));
    change_by_->setToolTip(tr("Positive: faster from that bar on; negative: slower"));
    change_by_->setValue(settings.accelerate_by * 100.0);
    const auto update_change = [this] { change_by_->setEnabled(change_at_->value() >= 1.0); };
    connect(change_at_, &QDoubleSpinBox::valueChanged, this, update_change);
    update_change();

    auto* form = new QFormLayout;
    form->addRow(enabled_);
    form->addRow(tr("Melody"), melody_row);
    form->addRow(tr("Tempo drift (±)"), drift_);
    form->addRow(tr("Drift period"), period_);
    form->addRow(tr("Onset jitter (sd)"), jitter_);
    form->addRow(tr("Jitter seed"), seed_);
    form->addRow(tr("Sudden tempo change"), change_at_);
    form->addRow(tr("Tempo change by"), change_by_);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    const auto update_ok = [this, buttons] {
        buttons->button(QDialogButtonBox::Ok)
            ->setEnabled(!enabled_->isChecked() || !melody_->text().trimmed().isEmpty());
    };
    connect(enabled_, &QCheckBox::toggled, this, update_ok);
    connect(melody_, &QLineEdit::textChanged, this, update_ok);
    update_ok();
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(buttons);
}

engine::PlayerSettings PlayerDialog::settings() const {
    engine::PlayerSettings s = given_;
    s.enabled = enabled_->isChecked();
    s.melody = melody_->text().trimmed().toStdString();
    s.drift = drift_->value() / 100.0;
    s.drift_period_bars = period_->value();
    s.jitter = jitter_->value() / 1000.0;
    s.seed = static_cast<std::uint32_t>(seed_->value());
    // Below bar 1 there is no change (the spin box's "never"); its size is kept as it was given.
    s.accelerate_at_bar = change_at_->value() >= 1.0 ? change_at_->value() : 0.0;
    s.accelerate_by =
        s.accelerate_at_bar >= 1.0 ? change_by_->value() / 100.0 : given_.accelerate_by;
    return s;
}

} // namespace duet::window
