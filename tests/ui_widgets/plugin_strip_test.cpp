// PluginStrip built from the project's plugins' real port descriptions, driven through a fake
// surface: the widget kinds, what moving them asks for, and what refresh() shows.
#include "fake_surface.hpp"
#include "plugin_descriptions.hpp"
#include "snapshot.hpp"
#include "widgets/plugin_strip.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

template <class Widget>
Widget* widget_of(const PluginStrip& strip, const char* symbol) {
    return qobject_cast<Widget*>(strip.control_widget(symbol));
}

TEST(ControlPorts, CarryUnitsAndTriggersFromTheDescription) {
    FakeSurface accompanist(controls_of(accompanist_uri));
    EXPECT_EQ(accompanist.find("tempo")->unit, "BPM");
    EXPECT_EQ(accompanist.find("lead")->unit, "s");
    EXPECT_EQ(accompanist.find("beats_per_bar")->unit, "");
    EXPECT_EQ(accompanist.find("melody_in"), nullptr); // not a control port
    EXPECT_TRUE(accompanist.find("chord")->output);

    FakeSurface robot(controls_of(robot_uri));
    EXPECT_EQ(robot.find("joint_1")->unit, "rad"); // the robot's own unit, with its symbol
    EXPECT_EQ(robot.find("controller")->unit, "Hz");
    EXPECT_TRUE(robot.find("reset")->trigger);
    EXPECT_TRUE(robot.find("reset")->toggled);
    EXPECT_FALSE(robot.find("emergency_stop")->trigger);
    EXPECT_EQ(FakeSurface(controls_of(meter_uri)).find("split_key")->unit, "note");
}

TEST(PluginStrip, BuildsTheAccompanistsWidgetsFromItsPorts) {
    FakeSurface surface(controls_of(accompanist_uri), "Duet Accompanist");
    PluginStrip strip(surface);
    EXPECT_EQ(strip.title(), "Duet Accompanist");
    EXPECT_EQ(strip.presets_box(), nullptr); // no presets in the bundle

    auto* tempo = widget_of<QSlider>(strip, "tempo");
    ASSERT_NE(tempo, nullptr);
    EXPECT_EQ(strip.kind("tempo"), ControlKind::continuous);
    EXPECT_EQ(tempo->value(), PluginStrip::kSliderSteps * 60 / 270); // 90 in [30, 300]
    EXPECT_EQ(strip.value_label("tempo")->text(), "90.0 BPM");
    EXPECT_EQ(strip.value_label("lead")->text(), "0.000 s");

    auto* beats = widget_of<QSpinBox>(strip, "beats_per_bar");
    ASSERT_NE(beats, nullptr);
    EXPECT_EQ(beats->minimum(), 1);
    EXPECT_EQ(beats->maximum(), 12);
    EXPECT_EQ(beats->value(), 4);
    // An integer port with a labelled minimum shows the label there.
    auto* velocity = widget_of<QSpinBox>(strip, "velocity");
    ASSERT_NE(velocity, nullptr);
    EXPECT_EQ(velocity->specialValueText(), "Follow the human");
    EXPECT_EQ(velocity->value(), 80);

    auto* anticipate = widget_of<QCheckBox>(strip, "anticipate");
    ASSERT_NE(anticipate, nullptr);
    EXPECT_FALSE(anticipate->isChecked());

    auto* key = widget_of<QComboBox>(strip, "key");
    ASSERT_NE(key, nullptr);
    ASSERT_EQ(key->count(), 25);
    EXPECT_EQ(key->itemText(0), "Auto");
    EXPECT_EQ(key->itemText(24), "Bm");
    EXPECT_EQ(key->currentText(), "C"); // the default, 0
    auto* strokes = widget_of<QComboBox>(strip, "strokes");
    ASSERT_NE(strokes, nullptr);
    EXPECT_EQ(strokes->count(), 4);
    EXPECT_EQ(strokes->currentText(), "Paper rule");

    // Outputs are labels; an enumeration shows its scale point.
    for (const char* output : {"bar", "tracked_tempo", "chord", "next_chord", "ck", "lstm_loaded"})
        EXPECT_NE(widget_of<QLabel>(strip, output), nullptr) << output;
    surface.write("chord", 5.0f);
    surface.write("next_chord", -1.0f);
    surface.write("tracked_tempo", 93.26f);
    surface.write("lstm_loaded", 1.0f);
    surface.write("bar", 12.0f);
    strip.refresh();
    EXPECT_EQ(strip.value_label("chord")->text(), "Am");
    EXPECT_EQ(strip.value_label("next_chord")->text(), "None");
    EXPECT_EQ(strip.value_label("tracked_tempo")->text(), "93.3 BPM");
    EXPECT_EQ(strip.value_label("lstm_loaded")->text(), "On");
    EXPECT_EQ(strip.value_label("bar")->text(), "12");
    save_snapshot(strip, "strip_accompanist");
}

TEST(PluginStrip, BuildsTheRobotsWidgetsFromItsPorts) {
    FakeSurface surface(controls_of(robot_uri), "Duet Robot");
    PluginStrip strip(surface);
    auto* mode = widget_of<QComboBox>(strip, "mode");
    ASSERT_NE(mode, nullptr);
    ASSERT_EQ(mode->count(), 3);
    EXPECT_EQ(mode->itemText(1), "Emulator");
    auto* controller = widget_of<QComboBox>(strip, "controller");
    ASSERT_NE(controller, nullptr);
    EXPECT_EQ(controller->currentText(), "CB3, 125 Hz");
    EXPECT_NE(widget_of<QSlider>(strip, "cue_lead"), nullptr);
    EXPECT_EQ(strip.value_label("cue_lead")->text(), "1.000 s");
    EXPECT_NE(widget_of<QCheckBox>(strip, "emergency_stop"), nullptr);
    EXPECT_EQ(strip.kind("reset"), ControlKind::trigger);
    EXPECT_NE(widget_of<QPushButton>(strip, "reset"), nullptr);
    auto* reconnect = widget_of<QCheckBox>(strip, "auto_reconnect");
    ASSERT_NE(reconnect, nullptr);
    EXPECT_TRUE(reconnect->isChecked());
    EXPECT_NE(widget_of<QSpinBox>(strip, "channel"), nullptr);

    surface.write("status", 6.0f);
    surface.write("joint_2", -1.5f);
    strip.refresh();
    EXPECT_EQ(strip.value_label("status")->text(), "Emergency stop");
    EXPECT_EQ(strip.value_label("joint_2")->text(), "-1.50 rad");
    save_snapshot(strip, "strip_robot");
}

TEST(PluginStrip, TheTitlesCheckBoxBypassesThePlugin) {
    FakeSurface plain(controls_of(accompanist_uri));
    EXPECT_FALSE(PluginStrip(plain).isCheckable()) << "a surface without bypass has no check box";

    FakeSurface surface(controls_of(accompanist_uri));
    surface.bypassable = true;
    PluginStrip strip(surface);
    ASSERT_TRUE(strip.isCheckable());
    EXPECT_TRUE(strip.isChecked());
    strip.setChecked(false);
    EXPECT_TRUE(surface.bypass);
    EXPECT_FALSE(strip.control_widget("tempo")->isEnabled()) << "a bypassed plugin's controls grey";
    strip.setChecked(true);
    EXPECT_FALSE(surface.bypass);
    // Bypassed elsewhere (a session opened): the strip shows it at the next refresh.
    surface.bypass = true;
    strip.refresh();
    EXPECT_FALSE(strip.isChecked());
    EXPECT_TRUE(surface.bypass);
}

TEST(PluginStrip, MovingAWidgetSetsItsControl) {
    FakeSurface surface(controls_of(accompanist_uri));
    PluginStrip strip(surface);

    widget_of<QSlider>(strip, "tempo")->setValue(PluginStrip::kSliderSteps / 2);
    ASSERT_FALSE(surface.sets.empty());
    EXPECT_EQ(surface.sets.back().first, "tempo");
    EXPECT_FLOAT_EQ(surface.sets.back().second, 165.0f); // the middle of [30, 300]
    EXPECT_EQ(strip.value_label("tempo")->text(), "165.0 BPM");

    widget_of<QSpinBox>(strip, "beats_per_bar")->setValue(3);
    EXPECT_EQ(surface.sets.back(), (std::pair<std::string, float>{"beats_per_bar", 3.0f}));

    widget_of<QCheckBox>(strip, "anticipate")->click();
    EXPECT_EQ(surface.sets.back(), (std::pair<std::string, float>{"anticipate", 1.0f}));

    auto* key = widget_of<QComboBox>(strip, "key");
    key->setCurrentIndex(0);
    emit key->activated(0); // what a user's choice emits
    EXPECT_EQ(surface.sets.back(), (std::pair<std::string, float>{"key", -1.0f}));
    auto* strokes = widget_of<QComboBox>(strip, "strokes");
    strokes->setCurrentIndex(3);
    emit strokes->activated(3);
    EXPECT_EQ(surface.sets.back(), (std::pair<std::string, float>{"strokes", 4.0f}));

    // Nothing moved by the program (refresh) is sent back.
    const std::size_t sent = surface.sets.size();
    surface.write("tempo", 120.0f);
    surface.write("beats_per_bar", 6.0f);
    strip.refresh();
    EXPECT_EQ(widget_of<QSlider>(strip, "tempo")->value(), PluginStrip::kSliderSteps * 90 / 270);
    EXPECT_EQ(strip.value_label("tempo")->text(), "120.0 BPM");
    EXPECT_EQ(widget_of<QSpinBox>(strip, "beats_per_bar")->value(), 6);
    EXPECT_EQ(surface.sets.size(), sent);
}

TEST(PluginStrip, ATriggerDropsOnceItsRiseReachedThePlugin) {
    FakeSurface surface(controls_of(robot_uri));
    PluginStrip strip(surface);
    surface.applied = false;
    widget_of<QPushButton>(strip, "reset")->click();
    EXPECT_EQ(surface.sets.back(), (std::pair<std::string, float>{"reset", 1.0f}));
    strip.refresh(); // not applied yet: stays high
    EXPECT_FLOAT_EQ(surface.value("reset"), 1.0f);
    surface.applied = true;
    strip.refresh();
    EXPECT_EQ(surface.sets.back(), (std::pair<std::string, float>{"reset", 0.0f}));
    const std::size_t sent = surface.sets.size();
    strip.refresh();
    EXPECT_EQ(surface.sets.size(), sent);
}

TEST(PluginStrip, ARefusedChangeShowsThePluginsValueAgain) {
    FakeSurface surface(controls_of(accompanist_uri));
    PluginStrip strip(surface);
    int refusals = 0;
    QObject::connect(&strip, &PluginStrip::control_refused, [&](const QString& symbol) {
        EXPECT_EQ(symbol, "octave");
        ++refusals;
    });
    surface.refuse = true;
    auto* octave = widget_of<QSpinBox>(strip, "octave");
    octave->setValue(5);
    EXPECT_EQ(refusals, 1);
    EXPECT_EQ(octave->value(), 3);
    EXPECT_FLOAT_EQ(surface.value("octave"), 3.0f);
}

TEST(PluginStrip, APresetLoadsAndTheInputsFollow) {
    FakeSurface surface(controls_of(accompanist_uri));
    surface.add_preset("Slow", {{"tempo", 60.0f}, {"anticipate", 1.0f}});
    surface.add_preset("Fast", {{"tempo", 180.0f}});
    PluginStrip strip(surface);
    QComboBox* presets = strip.presets_box();
    ASSERT_NE(presets, nullptr);
    ASSERT_EQ(presets->count(), 2);
    EXPECT_EQ(presets->itemText(0), "Slow");
    presets->setCurrentIndex(0);
    emit presets->activated(0);
    EXPECT_EQ(strip.value_label("tempo")->text(), "60.0 BPM");
    EXPECT_TRUE(widget_of<QCheckBox>(strip, "anticipate")->isChecked());
    EXPECT_TRUE(surface.sets.empty()); // the preset set them, not the strip
}

} // namespace
} // namespace duet::ui::test

namespace duet::ui::test {
namespace {

/// The robot's address, as its TTL describes it (InstanceSurface reads it so).
FakeSurface robot_with_address() {
    FakeSurface surface(controls_of(robot_uri), "Duet Robot");
    surface.add_parameter({"urn:robot#host", "Robot host", "The UR controller's address",
                           ControlParameter::Kind::text},
                          "192.168.1.10");
    surface.add_parameter(
        {"urn:robot#rtdePort", "RTDE port", "", ControlParameter::Kind::integer, 1.0, 65535.0},
        "30004");
    surface.add_parameter({"urn:robot#verbose", "Verbose", "", ControlParameter::Kind::toggle},
                          "0");
    return surface;
}

TEST(PluginStrip, ParametersAreEditedInTheirOwnRows) {
    FakeSurface surface = robot_with_address();
    PluginStrip strip(surface);
    auto* host = qobject_cast<QLineEdit*>(strip.parameter_widget("urn:robot#host"));
    auto* port = qobject_cast<QSpinBox*>(strip.parameter_widget("urn:robot#rtdePort"));
    auto* verbose = qobject_cast<QCheckBox*>(strip.parameter_widget("urn:robot#verbose"));
    ASSERT_NE(host, nullptr);
    ASSERT_NE(port, nullptr);
    ASSERT_NE(verbose, nullptr);
    EXPECT_EQ(strip.parameter_widget("urn:robot#nothing"), nullptr);
    EXPECT_EQ(host->text(), "192.168.1.10");
    EXPECT_EQ(host->toolTip(), "The UR controller's address");
    EXPECT_EQ(port->value(), 30004);
    EXPECT_EQ(port->minimum(), 1);
    EXPECT_EQ(port->maximum(), 65535);

    // A text is sent when its editing ends, and only when it changed.
    host->setText("ur5.lab");
    emit host->editingFinished();
    emit host->editingFinished();
    port->setValue(30010);
    verbose->setChecked(true);
    const std::vector<std::pair<std::string, std::string>> expected{
        {"urn:robot#host", "ur5.lab"}, {"urn:robot#rtdePort", "30010"}, {"urn:robot#verbose", "1"}};
    EXPECT_EQ(surface.parameter_sets, expected);
    EXPECT_TRUE(surface.sets.empty()); // no control port moved
}

TEST(PluginStrip, ParametersChangedElsewhereShowWithinASecondOfRefreshes) {
    FakeSurface surface = robot_with_address();
    PluginStrip strip(surface);
    auto* host = qobject_cast<QLineEdit*>(strip.parameter_widget("urn:robot#host"));
    ASSERT_NE(host, nullptr);
    surface.parameter_values[0] = "10.0.0.2"; // a session restored the plugin's state
    for (int i = 0; i < PluginStrip::kParameterRefreshEvery - 1; ++i)
        strip.refresh();
    EXPECT_EQ(host->text(), "192.168.1.10"); // not read back on every refresh
    strip.refresh();
    EXPECT_EQ(host->text(), "10.0.0.2");
}

TEST(PluginStrip, ARefusedParameterShowsThePluginsValueAgain) {
    FakeSurface surface = robot_with_address();
    PluginStrip strip(surface);
    QStringList refused;
    QObject::connect(&strip, &PluginStrip::parameter_refused,
                     [&](const QString& label) { refused << label; });
    surface.refuse = true;
    auto* host = qobject_cast<QLineEdit*>(strip.parameter_widget("urn:robot#host"));
    ASSERT_NE(host, nullptr);
    host->setText("elsewhere");
    emit host->editingFinished();
    EXPECT_EQ(refused, QStringList{"Robot host"});
    EXPECT_EQ(host->text(), "192.168.1.10");
    EXPECT_TRUE(surface.parameter_sets.empty());
}

} // namespace
} // namespace duet::ui::test
