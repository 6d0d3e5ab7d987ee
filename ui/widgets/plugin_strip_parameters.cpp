// PluginStrip's rows for the parameters a plugin lets its host set (patch:writable).
#include "widgets/plugin_strip.hpp"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLineEdit>
#include <QSignalBlocker>
#include <QSpinBox>
#include <algorithm>
#include <climits>
#include <cmath>
#include <locale>
#include <sstream>

namespace duet::ui {

namespace {

int int_bound(double value) {
    return int(std::clamp<double>(std::round(value), INT_MIN, INT_MAX));
}

std::string number_text(double value) {
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out << value;
    return out.str();
}

double number_of(const std::string& text) {
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double value = 0.0;
    in >> value;
    return in.fail() ? 0.0 : value;
}

} // namespace

void PluginStrip::add_parameter(ParameterRow& row) {
    auto* form = static_cast<QFormLayout*>(layout());
    const ControlParameter& p = row.parameter;
    const std::size_t at = parameter_rows_.size() - 1; // reserved: `row` stays where it is
    switch (p.kind) {
    case ControlParameter::Kind::text: {
        auto* edit = new QLineEdit(this);
        edit->setPlaceholderText(tr("not set"));
        connect(edit, &QLineEdit::editingFinished, this, [this, at, edit] {
            ParameterRow& r = parameter_rows_[at];
            const std::string text = edit->text().toStdString();
            if (text != r.shown)
                send_parameter(r, text);
        });
        row.widget = edit;
        break;
    }
    case ControlParameter::Kind::integer: {
        auto* spin = new QSpinBox(this);
        spin->setRange(int_bound(p.minimum), int_bound(p.maximum));
        spin->setKeyboardTracking(false); // one change when typing ends, not one per digit
        connect(spin, &QSpinBox::valueChanged, this,
                [this, at](int v) { send_parameter(parameter_rows_[at], std::to_string(v)); });
        row.widget = spin;
        break;
    }
    case ControlParameter::Kind::number: {
        auto* spin = new QDoubleSpinBox(this);
        spin->setRange(p.minimum, p.maximum);
        spin->setDecimals(3);
        spin->setKeyboardTracking(false);
        connect(spin, &QDoubleSpinBox::valueChanged, this,
                [this, at](double v) { send_parameter(parameter_rows_[at], number_text(v)); });
        row.widget = spin;
        break;
    }
    case ControlParameter::Kind::toggle: {
        auto* box = new QCheckBox(this);
        connect(box, &QCheckBox::toggled, this,
                [this, at](bool on) { send_parameter(parameter_rows_[at], on ? "1" : "0"); });
        row.widget = box;
        break;
    }
    }
    row.widget->setObjectName(QString::fromStdString(p.uri));
    if (!p.comment.empty())
        row.widget->setToolTip(QString::fromStdString(p.comment));
    show_parameter(row, surface_.parameter(row.index));
    form->addRow(QString::fromStdString(p.label), row.widget);
}

void PluginStrip::send_parameter(ParameterRow& row, const std::string& text) {
    if (surface_.set_parameter(row.index, text)) {
        row.shown = text;
        return;
    }
    emit parameter_refused(QString::fromStdString(row.parameter.label));
    show_parameter(row, surface_.parameter(row.index));
}

void PluginStrip::show_parameter(ParameterRow& row, const std::string& text) {
    row.shown = text;
    const QSignalBlocker blocker(row.widget);
    switch (row.parameter.kind) {
    case ControlParameter::Kind::text:
        static_cast<QLineEdit*>(row.widget)->setText(QString::fromStdString(text));
        break;
    case ControlParameter::Kind::integer:
        static_cast<QSpinBox*>(row.widget)->setValue(int_bound(number_of(text)));
        break;
    case ControlParameter::Kind::number:
        static_cast<QDoubleSpinBox*>(row.widget)->setValue(number_of(text));
        break;
    case ControlParameter::Kind::toggle:
        static_cast<QCheckBox*>(row.widget)->setChecked(text == "1");
        break;
    }
}

void PluginStrip::refresh_parameters() {
    for (ParameterRow& row : parameter_rows_) {
        if (row.widget->hasFocus())
            continue; // being edited
        const std::string value = surface_.parameter(row.index);
        if (value != row.shown)
            show_parameter(row, value);
    }
}

QWidget* PluginStrip::parameter_widget(std::string_view uri) const {
    for (const ParameterRow& r : parameter_rows_)
        if (r.parameter.uri == uri)
            return r.widget;
    return nullptr;
}

} // namespace duet::ui
