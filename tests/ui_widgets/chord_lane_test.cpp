// ChordLane: the chord names of the accompanist's class indices, and what it shows of its outputs.
#include "fake_surface.hpp"
#include "plugin_descriptions.hpp"
#include "snapshot.hpp"
#include "widgets/chord_lane.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

TEST(ChordLane, NamesTheSevenClassesAndNone) {
    const char* names[] = {"C", "Dm", "Em", "F", "G", "Am", "Bdim"};
    for (int i = 0; i < 7; ++i)
        EXPECT_EQ(ChordLane::chord_name(float(i)), names[i]);
    EXPECT_EQ(ChordLane::chord_name(-1.0f), "–");
    EXPECT_EQ(ChordLane::chord_name(7.0f), "–");
    EXPECT_EQ(ChordLane::chord_name(2.5f), "–");
    EXPECT_EQ(ChordLane::chord_name(std::nanf("")), "–");
}

TEST(ChordLane, ShowsTheAccompanistsOutputs) {
    FakeSurface accompanist(controls_of(accompanist_uri));
    ChordLane lane;
    lane.set_surface(&accompanist);
    EXPECT_EQ(lane.current_chord(), "–");
    EXPECT_EQ(lane.bar(), "Bar –");
    EXPECT_TRUE(lane.history().isEmpty());

    accompanist.write("bar", 3.0f);
    accompanist.write("chord", 4.0f);
    accompanist.write("next_chord", 0.0f);
    accompanist.write("ck", 2.0f);
    accompanist.write("tracked_tempo", 91.5f);
    lane.refresh();
    EXPECT_EQ(lane.current_chord(), "G");
    EXPECT_EQ(lane.next_chord(), "C");
    EXPECT_EQ(lane.strokes(), "CK 2  ●●");
    EXPECT_EQ(lane.bar(), "Bar 3");
    EXPECT_EQ(lane.tempo(), "91.5 BPM");

    accompanist.write("bar", 4.0f);
    accompanist.write("chord", 0.0f);
    accompanist.write("next_chord", 6.0f);
    accompanist.write("ck", 0.0f);
    lane.refresh();
    EXPECT_EQ(lane.current_chord(), "C");
    EXPECT_EQ(lane.next_chord(), "Bdim");
    EXPECT_EQ(lane.strokes(), "rest");
    EXPECT_EQ(lane.history(), (QStringList{"3: G", "4: C"}));
    save_snapshot(lane, "chord_lane", {640, 220});
}

TEST(ChordLane, KeepsTheLastBarsAndClearsOnANewPhrase) {
    ChordLane lane;
    for (int bar = 1; bar <= ChordLane::kHistoryBars + 3; ++bar)
        lane.show_values({float(bar % 7), -1.0f, 1.0f, float(bar), 90.0f});
    const QStringList history = lane.history();
    ASSERT_EQ(history.size(), ChordLane::kHistoryBars);
    EXPECT_EQ(history.front(), "4: G");
    EXPECT_EQ(history.back(), "11: G");

    // The chord of a bar may change after its bar line: the lane keeps the latest.
    lane.show_values({5.0f, -1.0f, 1.0f, 11.0f, 90.0f});
    EXPECT_EQ(lane.history().back(), "11: Am");
    // Bar 1 again: a new phrase.
    lane.show_values({1.0f, -1.0f, 1.0f, 1.0f, 90.0f});
    EXPECT_EQ(lane.history(), (QStringList{"1: Dm"}));
    // No phrase (bar 0): the lane stays.
    lane.show_values({-1.0f, -1.0f, 0.0f, 0.0f, 90.0f});
    EXPECT_EQ(lane.history(), (QStringList{"1: Dm"}));
    EXPECT_EQ(lane.bar(), "Bar –");
}

TEST(ChordLane, WithoutASurfaceShowsNothing) {
    ChordLane lane;
    lane.set_surface(nullptr);
    EXPECT_EQ(lane.current_chord(), "–");
    EXPECT_EQ(lane.tempo(), "– BPM");
}

// The accompanist's decision as it reported it: the chord chosen (here not the model's first: the
// melody heard weighs in), and the three likeliest of the model's seven, the likeliest first,
// rounded to a percent; a bar that rests.
TEST(ChordLane, ShowsTheLikeliestChordsOfTheLastDecision) {
    ChordLane lane;
    EXPECT_EQ(lane.candidates(), "");
    const float p[] = {0.21f, 0.05f, 0.12f, 0.08f, 0.46f, 0.07f, 0.01f}; // C Dm Em F G Am Bdim
    std::vector<ChordCandidate> all;
    for (int c = 0; c < 7; ++c)
        all.push_back({float(c), p[c]});
    lane.show_decision(5, 2.0f, all);
    EXPECT_EQ(lane.candidates(), "bar 5: Em — the model: G 46 % · C 21 % · Em 12 %");
    lane.show_decision(6, -1.0f, {});
    EXPECT_EQ(lane.candidates(), "bar 6: rests");
}

} // namespace
} // namespace duet::ui::test
