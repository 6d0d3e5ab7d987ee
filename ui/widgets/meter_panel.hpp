#pragma once

#include "widgets/control_surface.hpp"

#include <QList>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <cstdint>
#include <optional>

QT_BEGIN_NAMESPACE
class QChart;
class QChartView;
class QLabel;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
QT_END_NAMESPACE

namespace duet::ui {

/// What the meter panel shows: the meter plugin's output controls.
struct MeterValues {
    float last_tg = 0.0f;     ///< s, TG of the last complete bar
    float mean_abs_tg = 0.0f; ///< s, mean |TG|
    float si = 0.0f;          ///< synchronisation index, 0..1
    float mae = 0.0f;         ///< s, mean absolute keystroke deviation
    float bars_measured = 0.0f;
    unsigned valid = 0; ///< which of the above hold a value (the meter's valid_bits)
};

/// How well the two players keep together, live: SI, MAE and mean |TG| as big numbers ("–" until
/// the meter has a value for them), and a chart of the time gap TG = t_human − t_partner (ms) of
/// each measured bar, with a zero line.
///
/// The big numbers come from the meter plugin's output controls (symbols last_tg, mean_abs_tg, si,
/// mae, bars_measured, valid), by refresh() or directly by show_values(). The chart shows the
/// per-bar results the meter sends on its notify port, which the host hands on (show_bars()): one
/// point per measured bar at its bar number, however many bars close between two refreshes. Until
/// a host gives it bars (a host that does not hear the notify port), the chart is built from the
/// controls instead: each time bars_measured grows it takes last_tg as the TG of measured bar
/// number bars_measured, and a bars_measured below the last starts a new take and clears it.
class MeterPanel : public QWidget {
    Q_OBJECT
public:
    /// Bit values of MeterValues::valid (as the meter's valid output).
    static constexpr unsigned kLastTgValid = 1u << 0;
    static constexpr unsigned kMeanAbsTgValid = 1u << 1;
    static constexpr unsigned kSiValid = 1u << 2;
    static constexpr unsigned kMaeValid = 1u << 3;

    explicit MeterPanel(QWidget* parent = nullptr);

    /// The meter plugin (nullptr: none). The surface must outlive the panel or be replaced first.
    void set_surface(ControlSurface* meter);

    /// The texts of the big numbers ("0.998", "32.0 ms", "–").
    QString si_text() const;
    QString mae_text() const;
    QString mean_abs_tg_text() const;
    QString bars_text() const;
    /// Which voice the meter measures as the partner, as the host says ("the arm's keys (Duet
    /// Robot:keys_out)"); empty: not known.
    void set_partner(const QString& what);
    QString partner_text() const;
    /// The chart's points: (bar, TG in ms).
    QList<QPointF> time_gaps() const;
    /// The meter's own results of the take so far, as it sent them: (bar number, TG in ms) of
    /// each measured bar, in bar order. From the first call on the chart shows these.
    void show_bars(const QList<QPointF>& bar_time_gaps);
    QChart* chart() const { return chart_; }

public slots:
    void refresh();
    void show_values(const MeterValues& values);
    /// Forgets the chart's points (a new take).
    void clear();

private:
    using Port = std::optional<std::uint32_t>;
    void rescale();

    ControlSurface* surface_ = nullptr;
    Port last_tg_port_, mean_abs_tg_port_, si_port_, mae_port_, bars_port_, valid_port_;
    long last_bars_ = 0;
    bool from_messages_ = false; ///< the chart follows show_bars()

    QLabel* si_ = nullptr;
    QLabel* mae_ = nullptr;
    QLabel* mean_abs_tg_ = nullptr;
    QLabel* bars_ = nullptr;
    QLabel* partner_ = nullptr;
    QChart* chart_ = nullptr;
    QChartView* view_ = nullptr;
    QLineSeries* line_ = nullptr;
    QScatterSeries* points_ = nullptr;
    QLineSeries* zero_ = nullptr;
    QValueAxis* bar_axis_ = nullptr;
    QValueAxis* gap_axis_ = nullptr;
};

} // namespace duet::ui
