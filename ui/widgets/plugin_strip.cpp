#include "widgets/plugin_strip.hpp"

#include "widgets/value_text.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFontMetrics>
#include <QFormLayout>
#include <QFrame>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <algorithm>
#include <cmath>
#include <limits>

namespace duet::ui {

namespace {

int slider_position(const ControlPort& port, float value) {
    const double span = double(port.maximum) - double(port.minimum);
    if (!(span > 0.0) || !std::isfinite(value))
        return 0;
    const double t = std::clamp((double(value) - port.minimum) / span, 0.0, 1.0);
    return int(std::lround(t * PluginStrip::kSliderSteps));
}

float slider_value(const ControlPort& port, int position) {
    const double t = double(position) / PluginStrip::kSliderSteps;
    return float(port.minimum + t * (double(port.maximum) - double(port.minimum)));
}

/// The index of the scale point nearest `value`, or -1 when none is within half a step.
int choice_index(const ControlPort& port, float value) {
    int best = -1;
    float distance = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < port.scale_points.size(); ++i) {
        const float d = std::fabs(port.scale_points[i].value - value);
        if (d < distance) {
            distance = d;
            best = int(i);
        }
    }
    return distance < 0.5f ? best : -1;
}

int spin_bound(float value) {
    return int(std::clamp<double>(std::lround(value), std::numeric_limits<int>::min(),
                                  std::numeric_limits<int>::max()));
}

/// Bitwise-different values need redrawing; NaN never equals itself, so compare the bits.
bool same(float a, float b) {
    return a == b || (std::isnan(a) && std::isnan(b));
}

} // namespace

PluginStrip::PluginStrip(ControlSurface& surface, QWidget* parent)
    : QGroupBox(QString::fromStdString(surface.name()), parent), surface_(surface) {
    setObjectName(QStringLiteral("PluginStrip"));
    if (surface_.can_bypass()) {
        // The title's check box: on, the plugin runs; off, it is bypassed (its controls grey).
        setCheckable(true);
        setChecked(!surface_.bypassed());
        setToolTip(tr("Untick to bypass the plugin"));
        connect(this, &QGroupBox::toggled, this, [this](bool on) { surface_.set_bypassed(!on); });
    }
    auto* form = new QFormLayout(this);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);

    const std::vector<std::string> presets = surface_.presets();
    if (!presets.empty()) {
        presets_ = new QComboBox(this);
        presets_->setObjectName(QStringLiteral("presets"));
        for (const std::string& label : presets)
            presets_->addItem(QString::fromStdString(label));
        presets_->setPlaceholderText(tr("Choose a preset"));
        presets_->setCurrentIndex(-1);
        connect(presets_, &QComboBox::activated, this, [this](int i) {
            if (i < 0)
                return;
            if (!surface_.load_preset(std::size_t(i)))
                emit preset_failed(presets_->itemText(i));
            refresh();
        });
        form->addRow(tr("Preset"), presets_);
    }

    const std::vector<ControlPort>& ports = surface_.ports();
    rows_.reserve(ports.size());
    for (const ControlPort& port : ports)
        if (port.is_input()) {
            rows_.push_back(Row{port, control_kind(port)});
            add_input(rows_.back());
        }
    const std::vector<ControlParameter>& parameters = surface_.parameters();
    parameter_rows_.reserve(parameters.size());
    for (std::size_t i = 0; i < parameters.size(); ++i) {
        parameter_rows_.push_back(ParameterRow{i, parameters[i], nullptr, {}});
        add_parameter(parameter_rows_.back());
    }
    bool first_output = true;
    for (const ControlPort& port : ports)
        if (port.output) {
            if (first_output) {
                auto* line = new QFrame(this);
                line->setFrameShape(QFrame::HLine);
                line->setFrameShadow(QFrame::Sunken);
                form->addRow(line);
                first_output = false;
            }
            rows_.push_back(Row{port, ControlKind::continuous});
            add_output(rows_.back());
        }
}

void PluginStrip::add_input(Row& row) {
    auto* form = static_cast<QFormLayout*>(layout());
    const ControlPort& port = row.port;
    const std::size_t at = rows_.size() - 1; // rows_ is reserved: `row` stays where it is
    const QString name = QString::fromStdString(port.name);
    const QString symbol = QString::fromStdString(port.symbol);
    row.shown = surface_.control(port.index);

    switch (row.kind) {
    case ControlKind::toggle: {
        auto* box = new QCheckBox(this);
        connect(box, &QCheckBox::toggled, this,
                [this, at](bool on) { send(rows_[at], on ? 1.0f : 0.0f); });
        row.widget = box;
        form->addRow(name, box);
        break;
    }
    case ControlKind::trigger: {
        auto* button = new QPushButton(name, this);
        connect(button, &QPushButton::clicked, this, [this, at] {
            Row& r = rows_[at];
            send(r, 1.0f);
            r.pulse_pending = true;
        });
        row.widget = button;
        form->addRow(QString(), button);
        break;
    }
    case ControlKind::choice: {
        auto* box = new QComboBox(this);
        for (const ControlScalePoint& point : port.scale_points)
            box->addItem(QString::fromStdString(point.label), double(point.value));
        connect(box, &QComboBox::activated, this, [this, at](int i) {
            Row& r = rows_[at];
            if (i >= 0 && std::size_t(i) < r.port.scale_points.size())
                send(r, r.port.scale_points[std::size_t(i)].value);
        });
        row.widget = box;
        form->addRow(name, box);
        break;
    }
    case ControlKind::integer: {
        auto* spin = new QSpinBox(this);
        spin->setRange(spin_bound(port.minimum), spin_bound(port.maximum));
        spin->setKeyboardTracking(false); // one change when typing ends, not one per digit
        if (!port.unit.empty())
            spin->setSuffix(QLatin1Char(' ') + QString::fromStdString(port.unit));
        // A labelled minimum ("Follow the human" at 0) reads as its label.
        const std::string special = port.label_of(port.minimum);
        if (!special.empty())
            spin->setSpecialValueText(QString::fromStdString(special));
        connect(spin, &QSpinBox::valueChanged, this,
                [this, at](int v) { send(rows_[at], float(v)); });
        row.widget = spin;
        form->addRow(name, spin);
        break;
    }
    case ControlKind::continuous: {
        auto* holder = new QWidget(this);
        auto* line = new QHBoxLayout(holder);
        line->setContentsMargins(0, 0, 0, 0);
        auto* slider = new QSlider(Qt::Horizontal, holder);
        slider->setRange(0, kSliderSteps);
        slider->setPageStep(kSliderSteps / 20);
        auto* value = new QLabel(holder);
        value->setObjectName(symbol + QStringLiteral("_value"));
        value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        const QFontMetrics metrics(value->font());
        value->setMinimumWidth(std::max(metrics.horizontalAdvance(value_text(port, port.minimum)),
                                        metrics.horizontalAdvance(value_text(port, port.maximum))) +
                               metrics.horizontalAdvance(QLatin1Char('0')));
        line->addWidget(slider, 1);
        line->addWidget(value);
        connect(slider, &QSlider::valueChanged, this, [this, at](int position) {
            Row& r = rows_[at];
            const float v = slider_value(r.port, position);
            r.value->setText(value_text(r.port, v));
            send(r, v);
        });
        row.widget = slider;
        row.value = value;
        form->addRow(name, holder);
        break;
    }
    }
    row.widget->setObjectName(symbol);
    show_input(row, row.shown);
}

void PluginStrip::add_output(Row& row) {
    auto* form = static_cast<QFormLayout*>(layout());
    auto* label = new QLabel(this);
    label->setObjectName(QString::fromStdString(row.port.symbol));
    label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    row.widget = label;
    row.value = label;
    show_output(row, surface_.control(row.port.index));
    form->addRow(QString::fromStdString(row.port.name), label);
}

void PluginStrip::send(Row& row, float value) {
    if (surface_.set_control(row.port.index, value)) {
        row.shown = value;
        return;
    }
    emit control_refused(QString::fromStdString(row.port.symbol));
    show_input(row, surface_.control(row.port.index));
}

void PluginStrip::show_input(Row& row, float value) {
    row.shown = value;
    const QSignalBlocker blocker(row.widget);
    switch (row.kind) {
    case ControlKind::toggle:
        static_cast<QCheckBox*>(row.widget)->setChecked(value > 0.5f);
        break;
    case ControlKind::trigger:
        static_cast<QPushButton*>(row.widget)->setDown(false);
        break;
    case ControlKind::choice:
        static_cast<QComboBox*>(row.widget)->setCurrentIndex(choice_index(row.port, value));
        break;
    case ControlKind::integer:
        static_cast<QSpinBox*>(row.widget)->setValue(spin_bound(value));
        break;
    case ControlKind::continuous:
        static_cast<QSlider*>(row.widget)->setValue(slider_position(row.port, value));
        row.value->setText(value_text(row.port, value));
        break;
    }
}

void PluginStrip::show_output(Row& row, float value) {
    row.shown = value;
    row.value->setText(value_text(row.port, value));
}

void PluginStrip::refresh() {
    if (isCheckable() && isChecked() == surface_.bypassed()) {
        const QSignalBlocker quiet(this); // bypassed elsewhere (a session): show it
        setChecked(!surface_.bypassed());
    }
    for (Row& row : rows_) {
        const float value = surface_.control(row.port.index);
        if (row.port.output) {
            if (!same(value, row.shown))
                show_output(row, value);
            continue;
        }
        if (row.pulse_pending && surface_.changes_applied()) {
            row.pulse_pending = false;
            send(row, 0.0f);
            continue;
        }
        if (same(value, row.shown))
            continue;
        if (row.kind == ControlKind::continuous &&
            static_cast<QSlider*>(row.widget)->isSliderDown())
            continue;
        show_input(row, value);
    }
    if (++refreshes_ % kParameterRefreshEvery == 0)
        refresh_parameters();
}

const PluginStrip::Row* PluginStrip::row(std::string_view symbol) const {
    for (const Row& r : rows_)
        if (r.port.symbol == symbol)
            return &r;
    return nullptr;
}

QWidget* PluginStrip::control_widget(std::string_view symbol) const {
    const Row* r = row(symbol);
    return r ? r->widget : nullptr;
}

QLabel* PluginStrip::value_label(std::string_view symbol) const {
    const Row* r = row(symbol);
    return r ? r->value : nullptr;
}

ControlKind PluginStrip::kind(std::string_view symbol) const {
    const Row* r = row(symbol);
    return r ? r->kind : ControlKind::continuous;
}

} // namespace duet::ui
