#include "accompany/tempo_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

TEST(TempoTracker, ASteadyBeatAtThePriorChangesNothing) {
    TempoTracker t;
    t.start(1.0, 120.0);
    for (int i = 1; i <= 8; ++i)
        EXPECT_DOUBLE_EQ(t.observe(1.0 + 0.5 * i), i);
    EXPECT_DOUBLE_EQ(t.bpm(), 120.0);
    EXPECT_DOUBLE_EQ(t.time_of(16.0), 9.0);
    EXPECT_DOUBLE_EQ(t.position_at(2.25), 2.5);
}

TEST(TempoTracker, EighthNotesArePlacedOnHalfBeats) {
    TempoTracker t;
    t.start(0.0, 60.0);
    EXPECT_DOUBLE_EQ(t.observe(0.5), 0.5);
    EXPECT_DOUBLE_EQ(t.observe(1.0), 1.0);
    EXPECT_DOUBLE_EQ(t.observe(2.0), 2.0);
}

TEST(TempoTracker, ATempoTwentyPercentAboveThePriorIsLearned) {
    // Prior 100 BPM (0.6 s), the human plays 120 BPM (0.5 s).
    TempoTracker t;
    t.start(0.0, 100.0);
    for (int i = 1; i <= 12; ++i)
        t.observe(0.5 * i);
    EXPECT_NEAR(t.bpm(), 120.0, 0.5);
    EXPECT_NEAR(t.time_of(16.0), 8.0, 0.005);
}

TEST(TempoTracker, OnsetsBetweenGridPositionsAreSkipped) {
    TempoTracker t;
    t.start(0.0, 60.0);
    // 0.25 beats after beat 1: as far from 0.0 as from 0.5.
    EXPECT_TRUE(std::isnan(t.observe(1.25)));
    EXPECT_EQ(t.onsets_skipped(), 1);
    EXPECT_DOUBLE_EQ(t.bpm(), 60.0);
}

TEST(TempoTracker, NothingBeforeStartAndNoNonFiniteTimes) {
    TempoTracker t;
    EXPECT_TRUE(std::isnan(t.observe(1.0)));
    t.start(0.0, 90.0);
    EXPECT_TRUE(std::isnan(t.observe(std::nan(""))));
    EXPECT_DOUBLE_EQ(t.bpm(), 90.0);
}

TEST(TempoTracker, ThePriorIsClampedToTheTuningsBounds) {
    TempoTracker t;
    t.start(0.0, 5000.0);
    EXPECT_DOUBLE_EQ(t.bpm(), 300.0);
    t.start(0.0, std::nan(""));
    EXPECT_DOUBLE_EQ(t.bpm(), 90.0);
}

TEST(TempoTracker, ASuddenSlowDownIsNotTakenForADottedRhythm) {
    // 110 BPM, then from beat 8 on 77 BPM: 1.43 beats of 110 each, nearly a dotted quarter. The
    // hypothesis test re-fits from the last onset before the change and keeps the beat count.
    TempoTracker t;
    t.start(0.0, 110.0);
    const double fast = 60.0 / 110.0, slow = 60.0 / 77.0;
    for (int i = 1; i <= 8; ++i)
        t.observe(fast * i);
    double position = 0.0;
    for (int i = 1; i <= 8; ++i)
        position = t.observe(8 * fast + slow * i);
    EXPECT_EQ(t.recoveries(), 1);
    EXPECT_DOUBLE_EQ(position, 16.0);
    EXPECT_NEAR(t.bpm(), 77.0, 0.5);
    EXPECT_NEAR(t.time_of(20.0), 8 * fast + 12 * slow, 0.005);
}

TEST(TempoTracker, ASuddenSpeedUpIsFollowedOnTheRightBeats) {
    TempoTracker t;
    t.start(0.0, 110.0);
    const double before = 60.0 / 110.0, after = 60.0 / 143.0;
    for (int i = 1; i <= 8; ++i)
        t.observe(before * i);
    double position = 0.0;
    for (int i = 1; i <= 8; ++i)
        position = t.observe(8 * before + after * i);
    EXPECT_DOUBLE_EQ(position, 16.0);
    EXPECT_NEAR(t.bpm(), 143.0, 1.0);
}

TEST(TempoTracker, AFermataAcrossTheBarLineResumesOnIt) {
    // Quarter notes at 60 BPM; beat 4 (position 3) held two beats: the next onset is the bar line.
    TempoTracker t;
    t.start(0.0, 60.0);
    for (int i = 1; i <= 3; ++i)
        t.observe(i);
    EXPECT_DOUBLE_EQ(t.observe(5.0), 4.0);
    EXPECT_EQ(t.holds(), 1);
    EXPECT_DOUBLE_EQ(t.observe(6.0), 5.0);
    EXPECT_NEAR(t.bpm(), 60.0, 0.5);
}

TEST(TempoTracker, ANoteTiedOverTheBarLineAfterAnUnevenRhythmIsNoFermata) {
    // At 60 BPM: a dotted quarter, an eighth, then beat 3 held three beats to beat 2 of bar 2 (a
    // syncopation's tie, as pop melodies have). The next onset stays on beat 2.
    TempoTracker t;
    t.start(0.0, 60.0);
    t.observe(1.5);
    EXPECT_DOUBLE_EQ(t.observe(2.0), 2.0);
    EXPECT_DOUBLE_EQ(t.observe(5.0), 5.0);
    EXPECT_EQ(t.holds(), 0);
}

TEST(TempoTracker, ASteadySyncopatedMelodyIsNeverReFitted) {
    // Pop bars at 96 BPM, each played steadily for 16 bars. Their sixteenths fall between the
    // filter's grid positions: the tempo hypotheses must not find another tempo for them (the
    // first ended at 192 BPM, the last half a beat off, before the rules of docs/accompanist.md).
    const double beat = 60.0 / 96.0;
    const std::vector<std::vector<double>> bars = {
        {0.0, 1.0, 1.75, 2.5, 3.0},      // quarter, quarter, dotted eighth from the last sixteenth
        {0.0, 1.0, 1.5, 2.0, 2.75, 3.5}, // eighths and a tie from the last sixteenth of beat 3
        {0.0, 0.75, 1.0, 2.0, 2.75, 3.0}, {0.0, 1.0, 2.0, 2.75, 3.5},
        {0.0, 0.75, 1.5, 2.0, 2.75, 3.5}, // 3-3-2 in sixteenths, twice
    };
    for (const std::vector<double>& bar : bars) {
        TempoTracker t;
        t.start(0.0, 96.0);
        for (int b = 0; b < 16; ++b)
            for (const double p : bar)
                if (b > 0 || p > 0.0)
                    t.observe((4.0 * b + p) * beat);
        EXPECT_EQ(t.recoveries(), 0) << "bar starting " << bar[1] << ", " << bar[2];
        EXPECT_NEAR(t.time_of(64.0), 64.0 * beat, 0.01) << "bar starting " << bar[1];
        EXPECT_NEAR(t.bpm(), 96.0, 0.5);
    }
}

TEST(TempoTracker, AHalfNoteOnBeatThreeIsNoFermata) {
    TempoTracker t;
    t.start(0.0, 60.0);
    t.observe(1.0);
    EXPECT_DOUBLE_EQ(t.observe(2.0), 2.0);
    EXPECT_DOUBLE_EQ(t.observe(4.0), 4.0);
    EXPECT_EQ(t.holds(), 0);
}

TEST(TempoTracker, APickupStartsBeforeBarOneAndAShiftRenumbers) {
    TempoTracker t;
    t.start(1.0, 60.0, 4, -1.0);
    EXPECT_DOUBLE_EQ(t.time_of(0.0), 2.0);
    EXPECT_DOUBLE_EQ(t.observe(2.0), 0.0);
    t.shift(-1.0);
    EXPECT_DOUBLE_EQ(t.time_of(0.0), 3.0);
}

TEST(TempoTracker, AfterAWholeNoteTheBarLineWinsOverANearerHalfBeat) {
    // Quarter notes at 120 BPM, then a whole note played 15 % long: the next onset is 4.6 beats
    // on by the tracked tempo, 0.1 beat from the half beat and 0.6 from the bar line.
    TempoTracker t;
    t.start(0.0, 120.0);
    for (int i = 1; i <= 4; ++i)
        EXPECT_DOUBLE_EQ(t.observe(0.5 * i), i);
    EXPECT_DOUBLE_EQ(t.observe(2.0 + 4 * 0.5 * 1.15), 8.0);
    EXPECT_LT(t.bpm(), 120.0); // the long note's excess is drift, learnt, not a miss
    EXPECT_EQ(t.recoveries(), 0);
}

TEST(TempoTracker, AnAmbiguousDottedQuarterIsRevisedByTheOnsetsAfter) {
    // Quarter notes at 120 BPM; from beat 12 the human slows by 4 % a beat, which the filter
    // follows a few per cent behind. The dotted quarter from beat 18 then lands 1.61 tracked beats
    // on, nearer the bar line (a half note) than its half beat: taken for the bar line at first,
    // the other placement, followed beside it, explains the next three onsets better and wins.
    const auto time_of = [](double beats) {
        double t = 0.0;
        for (double x = 0.0; x < beats; x += 0.5)
            t += 0.25 * std::pow(1.04, std::max(0.0, x - 12.0));
        return t;
    };
    TempoTracker t;
    t.start(0.0, 120.0);
    for (int b = 1; b <= 18; ++b)
        EXPECT_DOUBLE_EQ(t.observe(time_of(b)), b);
    EXPECT_DOUBLE_EQ(t.observe(time_of(19.5)), 20.0); // ambiguous: the bar line for now
    t.observe(time_of(20.0));
    t.observe(time_of(21.0));
    EXPECT_DOUBLE_EQ(t.observe(time_of(22.0)), 22.0);
    EXPECT_EQ(t.revisions(), 1);
    EXPECT_EQ(t.recoveries(), 0);
    for (int b = 23; b <= 26; ++b)
        EXPECT_DOUBLE_EQ(t.observe(time_of(b)), b);
    EXPECT_NEAR(t.bpm(), 120.0 / std::pow(1.04, 14.0), 3.0);
}
} // namespace
} // namespace duet::accompany
