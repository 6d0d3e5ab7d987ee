#include "widgets/meter_panel.hpp"

#include "meter.lv2/meter_uris.hpp"
#include "plots/plot_style.hpp"

#include <QChart>
#include <QChartView>
#include <QFont>
#include <QGridLayout>
#include <QLabel>
#include <QLegend>
#include <QLineSeries>
#include <QPen>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace duet::ui {

namespace {

// The meter plugin's output symbols (its vocabulary).
constexpr const char* kLastTg = plugins::meter::symbols::last_tg;
constexpr const char* kMeanAbsTg = plugins::meter::symbols::mean_abs_tg;
constexpr const char* kSi = plugins::meter::symbols::si;
constexpr const char* kMae = plugins::meter::symbols::mae;
constexpr const char* kBarsMeasured = plugins::meter::symbols::bars_measured;
constexpr const char* kValid = plugins::meter::symbols::valid;
static_assert(MeterPanel::kLastTgValid == plugins::meter::valid_bits::last_tg &&
                  MeterPanel::kMeanAbsTgValid == plugins::meter::valid_bits::mean_abs_tg &&
                  MeterPanel::kSiValid == plugins::meter::valid_bits::si &&
                  MeterPanel::kMaeValid == plugins::meter::valid_bits::mae,
              "the panel reads the meter's valid bits");

/// Bars the chart shows at least, so that its first points do not fill it.
constexpr double kMinimumBars = 16.0;

QLabel* number_label(QWidget* parent, const QString& name) {
    auto* label = new QLabel(parent);
    label->setObjectName(name);
    QFont font = label->font();
    font.setPixelSize(34);
    font.setBold(true);
    label->setFont(font);
    label->setAlignment(Qt::AlignCenter);
    return label;
}

QString milliseconds(float seconds) {
    return QStringLiteral("%1 ms").arg(double(seconds) * 1000.0, 0, 'f', 1);
}

} // namespace

MeterPanel::MeterPanel(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("MeterPanel"));
    auto* column = new QVBoxLayout(this);

    auto* numbers = new QGridLayout;
    si_ = number_label(this, QStringLiteral("si"));
    mae_ = number_label(this, QStringLiteral("mae"));
    mean_abs_tg_ = number_label(this, QStringLiteral("mean_abs_tg"));
    const QString titles[] = {tr("SI"), tr("MAE"), tr("mean |TG|")};
    QLabel* const values[] = {si_, mae_, mean_abs_tg_};
    for (int i = 0; i < 3; ++i) {
        auto* title = new QLabel(titles[i], this);
        title->setAlignment(Qt::AlignCenter);
        numbers->addWidget(title, 0, i);
        numbers->addWidget(values[i], 1, i);
    }
    column->addLayout(numbers);
    bars_ = new QLabel(this);
    bars_->setObjectName(QStringLiteral("bars_measured"));
    bars_->setAlignment(Qt::AlignCenter);
    column->addWidget(bars_);
    partner_ = new QLabel(this);
    partner_->setObjectName(QStringLiteral("partner"));
    partner_->setAlignment(Qt::AlignCenter);
    partner_->setWordWrap(true);
    column->addWidget(partner_);
    set_partner({});

    chart_ = new_styled_chart(tr("Time gap per measured bar (human − partner)"));
    chart_->legend()->hide();
    bar_axis_ = new_value_axis(tr("bar"));
    gap_axis_ = new_value_axis(tr("TG (ms)"));
    chart_->addAxis(bar_axis_, Qt::AlignBottom);
    chart_->addAxis(gap_axis_, Qt::AlignLeft);
    zero_ = new QLineSeries();
    zero_->setPen(QPen(kReferenceColour, 1));
    line_ = new QLineSeries();
    line_->setPen(QPen(kSeriesColour.lighter(130), 1.5));
    points_ = new QScatterSeries();
    points_->setMarkerShape(QScatterSeries::MarkerShapeCircle);
    points_->setMarkerSize(7.0);
    points_->setColor(kSeriesColour);
    points_->setBorderColor(kSeriesColour);
    for (QAbstractSeries* series :
         {static_cast<QAbstractSeries*>(zero_), static_cast<QAbstractSeries*>(line_),
          static_cast<QAbstractSeries*>(points_)}) {
        chart_->addSeries(series);
        series->attachAxis(bar_axis_);
        series->attachAxis(gap_axis_);
    }
    view_ = new QChartView(chart_, this); // owns the chart
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setMinimumHeight(180);
    column->addWidget(view_, 1);

    rescale();
    show_values(MeterValues{});
}

void MeterPanel::set_surface(ControlSurface* meter) {
    surface_ = meter;
    const auto port = [this](const char* symbol) -> Port {
        if (surface_ == nullptr)
            return std::nullopt;
        const ControlPort* p = surface_->find(symbol);
        return p ? Port(p->index) : std::nullopt;
    };
    last_tg_port_ = port(kLastTg);
    mean_abs_tg_port_ = port(kMeanAbsTg);
    si_port_ = port(kSi);
    mae_port_ = port(kMae);
    bars_port_ = port(kBarsMeasured);
    valid_port_ = port(kValid);
    clear();
    refresh();
}

void MeterPanel::refresh() {
    MeterValues values;
    if (surface_ != nullptr) {
        const auto read = [this](const Port& p) { return p ? surface_->control(*p) : 0.0f; };
        values.last_tg = read(last_tg_port_);
        values.mean_abs_tg = read(mean_abs_tg_port_);
        values.si = read(si_port_);
        values.mae = read(mae_port_);
        values.bars_measured = read(bars_port_);
        const float valid = read(valid_port_);
        values.valid = std::isfinite(valid) && valid > 0.0f ? unsigned(std::lround(valid)) : 0u;
    }
    show_values(values);
}

void MeterPanel::show_values(const MeterValues& values) {
    const auto has = [&values](unsigned bit) { return (values.valid & bit) != 0; };
    si_->setText(has(kSiValid) ? QString::number(double(values.si), 'f', 3) : QStringLiteral("–"));
    mae_->setText(has(kMaeValid) ? milliseconds(values.mae) : QStringLiteral("–"));
    mean_abs_tg_->setText(has(kMeanAbsTgValid) ? milliseconds(values.mean_abs_tg)
                                               : QStringLiteral("–"));

    const long bars = std::isfinite(values.bars_measured) ? std::lround(values.bars_measured) : 0;
    bars_->setText(has(kLastTgValid) ? tr("%n bar(s) measured, last TG %1", nullptr, int(bars))
                                           .arg(milliseconds(values.last_tg))
                                     : tr("%n bar(s) measured", nullptr, int(bars)));
    if (bars < last_bars_ && !from_messages_)
        clear(); // a new take
    if (bars > last_bars_ && has(kLastTgValid) && !from_messages_) {
        const QPointF point(double(bars), double(values.last_tg) * 1000.0);
        line_->append(point);
        points_->append(point);
        rescale();
    }
    last_bars_ = bars;
}

void MeterPanel::show_bars(const QList<QPointF>& bar_time_gaps) {
    from_messages_ = true;
    if (bar_time_gaps == points_->points())
        return;
    line_->replace(bar_time_gaps);
    points_->replace(bar_time_gaps);
    rescale();
}

void MeterPanel::clear() {
    line_->clear();
    points_->clear();
    last_bars_ = 0;
    rescale();
}

void MeterPanel::rescale() {
    const QList<QPointF> gaps = points_->points();
    double last_bar = kMinimumBars;
    double low = 0.0;
    double high = 0.0;
    for (const QPointF& p : gaps) {
        last_bar = std::max(last_bar, p.x());
        low = std::min(low, p.y());
        high = std::max(high, p.y());
    }
    set_round_ticks(*bar_axis_, 0.5, last_bar + 0.5, 8, 1.0);
    const Range range = padded_range(low, high, 40.0, 0.08);
    set_round_ticks(*gap_axis_, range.low, range.high, 6);
    zero_->replace(QList<QPointF>{{0.5, 0.0}, {last_bar + 0.5, 0.0}});
}

QString MeterPanel::si_text() const {
    return si_->text();
}
QString MeterPanel::mae_text() const {
    return mae_->text();
}
QString MeterPanel::mean_abs_tg_text() const {
    return mean_abs_tg_->text();
}
QString MeterPanel::bars_text() const {
    return bars_->text();
}

QList<QPointF> MeterPanel::time_gaps() const {
    return points_->points();
}

void MeterPanel::set_partner(const QString& what) {
    partner_->setText(what.isEmpty() ? tr("Measuring: –") : tr("Measuring: %1").arg(what));
}

QString MeterPanel::partner_text() const {
    return partner_->text();
}

} // namespace duet::ui
