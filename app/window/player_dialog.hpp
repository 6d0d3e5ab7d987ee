#pragma once

#include "engine/session.hpp"

#include <QDialog>

QT_BEGIN_NAMESPACE
class QCheckBox;
class QDoubleSpinBox;
class QLineEdit;
class QSpinBox;
QT_END_NAMESPACE

namespace duet::window {

/// The built-in player's settings (engine::PlayerSettings): whether it plays, the melody it plays
/// as a stand-in human (a Standard MIDI File or a Duet score; Browse… chooses one), and how
/// humanly: tempo drift (± %, over a sine of so many bars) and onset jitter (ms), with its seed,
/// and a sudden change of tempo (from a bar on, so many % faster or slower; "never" by default).
class PlayerDialog : public QDialog {
    Q_OBJECT
public:
    explicit PlayerDialog(const engine::PlayerSettings& settings, QWidget* parent = nullptr);

    /// The settings the fields describe (the client name as it was given).
    engine::PlayerSettings settings() const;

    QCheckBox* enabled() const { return enabled_; }
    QLineEdit* melody() const { return melody_; }
    QDoubleSpinBox* drift_percent() const { return drift_; }
    QDoubleSpinBox* drift_period() const { return period_; }
    QDoubleSpinBox* jitter_ms() const { return jitter_; }
    QSpinBox* seed() const { return seed_; }
    /// The bar the sudden change comes at (1-based, 6.5: mid-bar 6); its minimum, 0, is "never".
    QDoubleSpinBox* change_at_bar() const { return change_at_; }
    QDoubleSpinBox* change_percent() const { return change_by_; }

private:
    engine::PlayerSettings given_;
    QCheckBox* enabled_ = nullptr;
    QLineEdit* melody_ = nullptr;
    QDoubleSpinBox* drift_ = nullptr;
    QDoubleSpinBox* period_ = nullptr;
    QDoubleSpinBox* jitter_ = nullptr;
    QSpinBox* seed_ = nullptr;
    QDoubleSpinBox* change_at_ = nullptr;
    QDoubleSpinBox* change_by_ = nullptr;
};

} // namespace duet::window
