#pragma once

#include "widgets/control_kind.hpp"
#include "widgets/control_surface.hpp"

#include <QGroupBox>
#include <string>
#include <string_view>
#include <vector>

QT_BEGIN_NAMESPACE
class QComboBox;
class QLabel;
QT_END_NAMESPACE

namespace duet::ui {

/// One strip of the rack: a plugin's controls, generated from its surface's ports. The title is
/// the plugin's name; a presets box comes first when the plugin has presets; then a row per
/// control input, its widget chosen by control_kind() (check box, pulse button, combo box of the
/// scale points, spin box, or slider with its value beside it, in the port's range and unit);
/// then a row per parameter the plugin lets its host set (patch:writable: a line edit for text,
/// a spin box for a number, a check box for a toggle), applied when editing ends and read back
/// from the plugin about once a second (not while being edited); then a read-only indicator per
/// control output (its value_text(): an enumeration's label).
///
/// Moving a widget calls set_control() at once. refresh() (the window calls it from a timer,
/// about 30 times a second) reads the outputs, drops a pulsed trigger once its rise reached the
/// plugin, and shows input values changed elsewhere (a preset, a session, another widget), except
/// on a slider being dragged. Nothing blocks. When the surface can bypass the plugin, the title
/// carries a check box: unticked, the plugin is bypassed (and its controls are greyed).
///
/// The surface must outlive the strip.
class PluginStrip : public QGroupBox {
    Q_OBJECT
public:
    explicit PluginStrip(ControlSurface& surface, QWidget* parent = nullptr);

    ControlSurface& surface() const { return surface_; }

    /// The widget made for port `symbol`: for an input its QCheckBox, QPushButton, QComboBox,
    /// QSpinBox or QSlider; for an output its QLabel. nullptr when there is no such control port.
    QWidget* control_widget(std::string_view symbol) const;
    /// The text shown beside a slider or in an output's indicator; nullptr for other kinds.
    QLabel* value_label(std::string_view symbol) const;
    /// The kind of widget made for input `symbol`.
    ControlKind kind(std::string_view symbol) const;
    /// The widget made for parameter `uri` (QLineEdit, QSpinBox, QDoubleSpinBox or QCheckBox), or
    /// nullptr.
    QWidget* parameter_widget(std::string_view uri) const;
    /// How many refresh() calls apart parameters are read back (reading one asks the plugin to
    /// save its state).
    static constexpr int kParameterRefreshEvery = 30;
    /// The presets box, or nullptr when the plugin has no presets.
    QComboBox* presets_box() const { return presets_; }

    /// Slider positions across a continuous port's range.
    static constexpr int kSliderSteps = 1000;

public slots:
    void refresh();

signals:
    /// A change the surface refused (queue full, plugin gone): the widget shows the old value.
    void control_refused(const QString& symbol);
    /// A parameter's new value the surface refused (it does not read, is out of range, or the
    /// plugin is not taking changes): the widget shows the plugin's value again.
    void parameter_refused(const QString& label);
    /// A preset the surface could not load.
    void preset_failed(const QString& label);

private:
    struct Row {
        ControlPort port;
        ControlKind kind = ControlKind::continuous;
        QWidget* widget = nullptr;
        QLabel* value = nullptr;
        float shown = 0.0f;         ///< the value the widget shows
        bool pulse_pending = false; ///< a trigger was raised and must drop again
    };

    struct ParameterRow {
        std::size_t index = 0; ///< in surface_.parameters()
        ControlParameter parameter;
        QWidget* widget = nullptr;
        std::string shown; ///< the value the widget shows, as text
    };
    void add_parameter(ParameterRow& row);
    void send_parameter(ParameterRow& row, const std::string& text);
    void show_parameter(ParameterRow& row, const std::string& text);
    void refresh_parameters();
    void add_input(Row& row);
    void add_output(Row& row);
    void send(Row& row, float value);
    void show_input(Row& row, float value);
    void show_output(Row& row, float value);
    const Row* row(std::string_view symbol) const;

    ControlSurface& surface_;
    QComboBox* presets_ = nullptr;
    std::vector<Row> rows_;
    std::vector<ParameterRow> parameter_rows_;
    int refreshes_ = 0;
};

} // namespace duet::ui
