// The player's dialog on its own (no JACK): its fields show the settings given, and an edit of
// each comes back in settings().
#include "window/player_dialog.hpp"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSpinBox>

#include <gtest/gtest.h>

namespace duet::window {
namespace player_dialog_test {

engine::PlayerSettings humanised() {
    engine::PlayerSettings s;
    s.enabled = true;
    s.melody = "ode_to_joy.mid";
    s.drift = 0.1;
    s.drift_period_bars = 6.0;
    s.jitter = 0.015;
    s.seed = 7;
    s.accelerate_at_bar = 6.5;
    s.accelerate_by = -0.3;
    return s;
}

TEST(PlayerDialog, ShowsTheSettingsAndGivesThemBackUnchanged) {
    const engine::PlayerSettings given = humanised();
    const PlayerDialog dialog(given);
    EXPECT_TRUE(dialog.enabled()->isChecked());
    EXPECT_EQ(dialog.melody()->text().toStdString(), "ode_to_joy.mid");
    EXPECT_DOUBLE_EQ(dialog.drift_percent()->value(), 10.0);
    EXPECT_DOUBLE_EQ(dialog.jitter_ms()->value(), 15.0);
    EXPECT_DOUBLE_EQ(dialog.change_at_bar()->value(), 6.5);
    EXPECT_DOUBLE_EQ(dialog.change_percent()->value(), -30.0);
    EXPECT_TRUE(dialog.change_percent()->isEnabled());
    EXPECT_EQ(dialog.settings(), given);
}

TEST(PlayerDialog, ASuddenTempoChangeIsSetAndTurnedOff) {
    engine::PlayerSettings steady = humanised();
    steady.accelerate_at_bar = 0.0;
    steady.accelerate_by = 0.0;
    PlayerDialog dialog(steady);
    EXPECT_EQ(dialog.change_at_bar()->text().toStdString(), "never");
    EXPECT_FALSE(dialog.change_percent()->isEnabled()) << "no change: nothing to size";
    dialog.change_at_bar()->setValue(5.0);
    EXPECT_TRUE(dialog.change_percent()->isEnabled());
    dialog.change_percent()->setValue(20.0);
    engine::PlayerSettings faster = steady;
    faster.accelerate_at_bar = 5.0;
    faster.accelerate_by = 0.2;
    EXPECT_EQ(dialog.settings(), faster);
    // Back to "never": no change, and the size the session had is kept.
    dialog.change_at_bar()->setValue(0.0);
    EXPECT_EQ(dialog.settings(), steady);
    // The slowest it takes is 80 % slower (the player refuses -90 % and below).
    dialog.change_at_bar()->setValue(2.0);
    dialog.change_percent()->setValue(-95.0);
    EXPECT_DOUBLE_EQ(dialog.settings().accelerate_by, -0.8);
}

} // namespace player_dialog_test
} // namespace duet::window
