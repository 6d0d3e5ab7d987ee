// MeterPanel: the meter's outputs as big numbers, and the time-gap chart built as bars are
// measured.
#include "fake_surface.hpp"
#include "plugin_descriptions.hpp"
#include "snapshot.hpp"
#include "widgets/meter_panel.hpp"

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

constexpr float kAllValid = 63.0f;

TEST(MeterPanel, ShowsDashesUntilTheMeterHasValues) {
    FakeSurface meter(controls_of(meter_uri));
    MeterPanel panel;
    panel.set_surface(&meter);
    EXPECT_EQ(panel.si_text(), "–");
    EXPECT_EQ(panel.mae_text(), "–");
    EXPECT_EQ(panel.mean_abs_tg_text(), "–");
    EXPECT_TRUE(panel.time_gaps().isEmpty());

    // Values without their valid bits are not shown.
    meter.write("si", 0.9f);
    meter.write("valid", float(MeterPanel::kSiValid));
    meter.write("mae", 0.05f);
    panel.refresh();
    EXPECT_EQ(panel.si_text(), "0.900");
    EXPECT_EQ(panel.mae_text(), "–");
}

TEST(MeterPanel, SaysWhichVoiceItMeasures) {
    MeterPanel panel;
    EXPECT_EQ(panel.partner_text(), "Measuring: –");
    panel.set_partner("the arm's keys (simulation mode) — Duet Robot:keys_out");
    EXPECT_EQ(panel.partner_text(),
              "Measuring: the arm's keys (simulation mode) — Duet Robot:keys_out");
}

TEST(MeterPanel, AddsAPointPerMeasuredBarAndClearsOnANewTake) {
    FakeSurface meter(controls_of(meter_uri));
    MeterPanel panel;
    panel.set_surface(&meter);
    const float gaps[] = {0.031f, -0.012f, 0.024f, 0.058f, -0.004f, 0.017f};
    for (int bar = 1; bar <= 6; ++bar) {
        meter.write("last_tg", gaps[bar - 1]);
        meter.write("bars_measured", float(bar));
        meter.write("mean_abs_tg", 0.023f);
        meter.write("si", 0.998f);
        meter.write("mae", 0.032f);
        meter.write("valid", kAllValid);
        panel.refresh();
        panel.refresh(); // nothing new: no second point
    }
    EXPECT_EQ(panel.si_text(), "0.998");
    EXPECT_EQ(panel.mae_text(), "32.0 ms");
    EXPECT_EQ(panel.mean_abs_tg_text(), "23.0 ms");
    EXPECT_EQ(panel.bars_text(), "6 bar(s) measured, last TG 17.0 ms");
    const QList<QPointF> points = panel.time_gaps();
    ASSERT_EQ(points.size(), 6);
    for (int i = 0; i < 6; ++i) {
        EXPECT_DOUBLE_EQ(points[i].x(), i + 1.0);
        EXPECT_NEAR(points[i].y(), gaps[i] * 1000.0, 1e-3);
    }
    save_snapshot(panel, "meter_panel", {640, 420});

    meter.write("bars_measured", 0.0f);
    meter.write("valid", 0.0f);
    panel.refresh();
    EXPECT_TRUE(panel.time_gaps().isEmpty());
    EXPECT_EQ(panel.si_text(), "–");
    meter.write("bars_measured", 1.0f);
    meter.write("last_tg", 0.01f);
    meter.write("valid", kAllValid);
    panel.refresh();
    ASSERT_EQ(panel.time_gaps().size(), 1);
    EXPECT_NEAR(panel.time_gaps()[0].y(), 10.0, 1e-3);
}

// Given the meter's own per-bar results, the chart shows each measured bar at its number, bars
// 2, 3 and 5 here (bar 4 had no partner downbeat), two of them closed between two refreshes; the
// controls then add no point of their own.
TEST(MeterPanel, ShowsTheMetersBarsAtTheirNumbers) {
    FakeSurface meter(controls_of(meter_uri));
    MeterPanel panel;
    panel.set_surface(&meter);
    panel.show_bars({{2.0, 31.0}, {3.0, -12.0}});
    panel.show_bars({{2.0, 31.0}, {3.0, -12.0}, {5.0, 24.0}});
    meter.write("last_tg", 0.024f);
    meter.write("bars_measured", 3.0f);
    meter.write("valid", kAllValid);
    panel.refresh();
    const QList<QPointF> points = panel.time_gaps();
    ASSERT_EQ(points.size(), 3);
    EXPECT_EQ(points[0], QPointF(2.0, 31.0));
    EXPECT_EQ(points[1], QPointF(3.0, -12.0));
    EXPECT_EQ(points[2], QPointF(5.0, 24.0));
    EXPECT_EQ(panel.bars_text(), "3 bar(s) measured, last TG 24.0 ms");
    panel.show_bars({});
    EXPECT_TRUE(panel.time_gaps().isEmpty());
}

} // namespace
} // namespace duet::ui::test
