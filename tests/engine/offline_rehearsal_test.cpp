// A session played by the offline backend (engine::OfflineRehearsal): the same plugins, settings
// and rules as on JACK, from a simulated clock. The melody is four bars at 120 BPM, C E G C |
// C E G C | G B D G | C (whole), so that the template model's chords are worked by hand as in
// tests/plugins/accompanist_take.hpp: C under bars 2 and 3, G under bar 4, C under bar 5, each
// struck on its bar line, 2 s apart from the first note. Bar 5's chord sounds after the melody:
// the meter measures bars 2 to 4.
#include "engine/offline_rehearsal.hpp"
#include "engine/session.hpp"
#include "engine_fixture.hpp"
#include "offline_session.hpp"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

namespace duet::engine::test {
namespace {

class OfflineRehearsalTest : public ::testing::Test {
protected:
    ScratchDir scratch{"offline-rehearsal-test"};
    const std::filesystem::path melody = write_four_bars(scratch.path);
};

TEST_F(OfflineRehearsalTest, WithoutAnArmTheChordsAreStruckOnTheBarLinesAndMeasured) {
    OfflineRehearsal rehearsal(four_bar_session(melody, false), offline_options(256));
    EXPECT_FALSE(rehearsal.arm_link().arm_active);
    EXPECT_EQ(rehearsal.arm_link().partner_port, "Duet Accompanist:chords_out");
    EXPECT_EQ(rehearsal.accompanist()->control("lead"), 0.0f);
    const RecordedTake take = rehearsal.play();
    ASSERT_EQ(take.melody.size(), 13u);
    const std::vector<Stroke> strokes = strokes_of(take.chords);
    ASSERT_EQ(strokes.size(), 4u);
    const std::vector<std::vector<int>> chords = {{0, 4, 7}, {0, 4, 7}, {2, 7, 11}, {0, 4, 7}};
    for (std::size_t b = 0; b < strokes.size(); ++b) {
        EXPECT_NEAR(strokes[b].time, 2.0 * static_cast<double>(b + 1), 1e-9) << "bar " << b + 2;
        EXPECT_EQ(strokes[b].pitch_classes, chords[b]) << "bar " << b + 2;
    }
    // The meter measured bars 2 to 4 on the same frames: TG 0.
    ASSERT_EQ(take.meter_bars.size(), 5u);
    int measured = 0;
    for (const auto& bar : take.meter_bars)
        if (bar.time_gap) {
            ++measured;
            EXPECT_NEAR(*bar.time_gap, 0.0, 1e-9) << "bar " << bar.number;
        }
    EXPECT_EQ(measured, 3);
    EXPECT_EQ(take.meter.at("bars_measured"), 3.0f);
    EXPECT_EQ(take.still_sounding, 0u);
    EXPECT_EQ(take.partner, "the chords");
}

TEST_F(OfflineRehearsalTest, TheSimulatedArmStrikesTheSameChordsOnTheBarLinesAtItsLead) {
    OfflineRehearsal rehearsal(four_bar_session(melody, true), offline_options(256));
    const ArmLinkState& arm = rehearsal.arm_link();
    ASSERT_TRUE(arm.arm_active);
    EXPECT_EQ(arm.partner_port, "Duet Robot:keys_out");
    EXPECT_GT(arm.required_lead, 0.2);
    EXPECT_EQ(rehearsal.accompanist()->control("anticipate"), 1.0f);
    EXPECT_NEAR(rehearsal.accompanist()->control("lead"), arm.lead, 1e-6);
    const RecordedTake take = rehearsal.play();
    const std::vector<Stroke> strokes = strokes_of(take.chords);
    ASSERT_EQ(strokes.size(), 4u);
    const std::vector<std::vector<int>> chords = {{0, 4, 7}, {0, 4, 7}, {2, 7, 11}, {0, 4, 7}};
    for (std::size_t b = 0; b < strokes.size(); ++b) {
        // The arm's keys sound when the cue said, within one of its control cycles (8 ms).
        EXPECT_NEAR(strokes[b].time, 2.0 * static_cast<double>(b + 1), 0.008) << "bar " << b + 2;
        EXPECT_EQ(strokes[b].pitch_classes, chords[b]) << "bar " << b + 2;
    }
    EXPECT_EQ(rehearsal.robot()->control("late_cues"), 0.0f);
    EXPECT_EQ(take.meter.at("bars_measured"), 3.0f);
    EXPECT_LT(take.meter.at("mean_abs_tg"), 0.008f);
    // Free-wheeling, the same session comes out the same.
    OfflineRehearsal again(four_bar_session(melody, true), offline_options(256));
    EXPECT_EQ(again.play().chords, take.chords);
}

TEST_F(OfflineRehearsalTest, TheTakeIsWrittenInTheLiveTakesSchemaWithTheMetersBars) {
    OfflineRehearsal rehearsal(four_bar_session(melody, false), offline_options(256));
    RecordedTake take = rehearsal.play();
    take.soundfont.clear();
    const TakeFiles files = write_take(take, scratch.path / "take");
    std::ifstream in(files.json);
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* key : {"\"partner\"", "\"strokes\"", "\"analysis\"", "\"meter\"",
                            "\"meter_bars\"", "\"accompanist_outputs\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    EXPECT_NE(json.find("\"bars_measured\": 3"), std::string::npos);
}

TEST_F(OfflineRehearsalTest, ASessionWithoutAPlayerIsRefused) {
    Session session = four_bar_session(melody, false);
    session.player.enabled = false;
    EXPECT_THROW(OfflineRehearsal(session, offline_options(256)), std::invalid_argument);
}

} // namespace
} // namespace duet::engine::test
