// Tempo following against real players' departures from a steady beat: sudden changes of ±30 %
// (at a bar line and mid-bar), a fermata, rubato, and a pickup before bar 1 (set, and detected).
// Each case is a simulated human (accompany::humanize) run through the real engine; the known
// answer is the human's downbeat onsets. TG = t_human - t_chord at each downbeat (the meter's
// definition), "bar k after" the k-th downbeat after the change. The table the docs quote is
// printed by TempoFollowing.PrintsTheTable (docs/accompanist.md).
#include "accompany/engine.hpp"
#include "accompany/humanize.hpp"
#include "performance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

using test::kRate;
constexpr int kBarsAfter = 6;
constexpr std::uint32_t kSeeds = 5;

/// What a case plays: the melody's notes (written, at `bpm`), which of them are the downbeats
/// (index by bar, bar 1 first), and the prior the accompanist is given.
struct Melody {
    std::vector<midi::Note> notes;
    std::vector<std::size_t> downbeats; ///< note index of bar b's downbeat at [b - 1]
    double bpm = 110.0;
};

/// `bars` bars of quarter notes up and down the C major scale from t = 0.5 s.
Melody scale(int bars, double bpm) {
    const int steps[] = {60, 62, 64, 65, 67, 69, 71, 72, 71, 69, 67, 65, 64, 62};
    std::vector<int> pitches;
    for (int i = 0; i < 4 * bars; ++i)
        pitches.push_back(steps[i % 14]);
    Melody m;
    m.notes = test::quarter_notes(pitches, bpm, 0.5);
    for (int b = 0; b < bars; ++b)
        m.downbeats.push_back(static_cast<std::size_t>(4 * b));
    m.bpm = bpm;
    return m;
}

/// A one-beat pickup, then `bars` bars of a half note and two quarters (the long note on the
/// downbeat: the metrical evidence a pickup is found by).
Melody with_pickup(int bars, double bpm) {
    const double beat = 60.0 / bpm;
    Melody m;
    m.bpm = bpm;
    auto add = [&](int pitch, double on, double beats) {
        midi::Note n;
        n.pitch = static_cast<std::uint8_t>(pitch);
        n.velocity = 90;
        n.on = on;
        n.off = on + 0.9 * beats * beat;
        m.notes.push_back(n);
    };
    const int tune[] = {67, 64, 65, 72, 71, 69, 67, 65, 64, 62, 60, 62};
    add(60, 0.5, 1.0);
    for (int b = 0; b < bars; ++b) {
        const double line = 0.5 + beat * (1 + 4 * b);
        m.downbeats.push_back(m.notes.size());
        add(tune[(3 * b) % 12], line, 2.0);
        add(tune[(3 * b + 1) % 12], line + 2 * beat, 1.0);
        add(tune[(3 * b + 2) % 12], line + 3 * beat, 1.0);
    }
    return m;
}

struct Case {
    std::string name;
    Melody melody;
    HumanizeOptions human;
    Settings settings;
    int first_after = 2;  ///< the bar whose downbeat is the first after the change
    double new_bpm = 0.0; ///< the tempo after the change (for "a wrong beat"), 0: the written
};

Settings follower(double bpm) {
    Settings s;
    s.tempo_bpm = bpm;
    s.model = ModelChoice::template_baseline;
    s.harmony = Harmony::bar; // one stroke on each downbeat, no corrections: TG per bar is plain
    s.strokes = 1;
    return s;
}

Case sudden(const std::string& name, double at_bar, double by) {
    Case c;
    c.name = name;
    c.melody = scale(24, 110.0);
    c.human.bpm = 110.0;
    c.human.accelerate_at_bar = at_bar;
    c.human.accelerate_by = by;
    c.human.jitter = 0.01;
    c.settings = follower(110.0);
    c.first_after = static_cast<int>(std::floor(at_bar)) + 1;
    c.new_bpm = 110.0 * (1.0 + by);
    return c;
}

Case fermata() {
    Case c;
    c.name = "fermata (beat 4 of bar 8 held 2x)";
    c.melody = scale(20, 100.0);
    c.human.bpm = 100.0;
    c.human.fermata_at_bar = 8.75;
    c.human.fermata_hold = 2.0;
    c.human.jitter = 0.01;
    c.settings = follower(100.0);
    c.first_after = 9;
    return c;
}

Case rubato() {
    Case c;
    c.name = "rubato (+-10 % over 2 bars)";
    c.melody = scale(16, 100.0);
    c.human.bpm = 100.0;
    c.human.rubato = 0.1;
    c.human.rubato_period_bars = 2.0;
    c.human.jitter = 0.01;
    c.settings = follower(100.0);
    c.first_after = 2;
    return c;
}

Case pickup(bool detected) {
    Case c;
    c.name = detected ? "pickup of 1 beat, detected" : "pickup of 1 beat, set";
    c.melody = with_pickup(12, 100.0);
    c.human.bpm = 100.0;
    c.human.jitter = 0.01;
    c.settings = follower(100.0);
    c.settings.pickup_beats = detected ? -1.0 : 1.0;
    c.first_after = 2;
    return c;
}

struct Take {
    std::vector<double> gaps; ///< TG (s) at bar first_after + k, k = 0.., NaN where no chord
    double detected_pickup = 0.0;
    int recoveries = 0;
};

/// TG per bar from first_after on: the human's downbeat onset minus the one stroke of that bar.
Take run(const Case& c, std::uint32_t seed) {
    HumanizeOptions o = c.human;
    o.seed = seed;
    const auto human = humanize(c.melody.notes, o);
    Engine engine(kRate, c.settings, nullptr);
    const auto performance = test::perform(engine, test::note_events(human, kRate),
                                           std::llround(human.back().off * kRate) + 96000);
    const auto strokes = test::stroke_frames(performance.chords);
    // With one stroke a bar and no corrections, the k-th stroke is the k-th played bar's.
    std::vector<int> played;
    for (const BarReport& r : performance.reports)
        if (r.played)
            played.push_back(r.bar);
    Take out;
    out.detected_pickup = engine.detected_pickup();
    out.recoveries = engine.tracker().recoveries();
    // Bars of the melody, counted from the engine's bar 1 (after a pickup found late the engine's
    // bar numbers run behind by one, bar 2 being stretched).
    const int bars = static_cast<int>(c.melody.downbeats.size());
    for (int bar = c.first_after; bar <= bars; ++bar) {
        const double human_time = human[c.melody.downbeats[static_cast<std::size_t>(bar - 1)]].on;
        // The stroke nearest the human's downbeat.
        double gap = std::nan("");
        for (const auto f : strokes)
            if (std::isnan(gap) || std::abs(human_time - f / kRate) < std::abs(gap))
                gap = human_time - f / kRate;
        out.gaps.push_back(gap);
    }
    return out;
}

struct Figures {
    std::array<double, kBarsAfter> mean{}, max{};
    double worst_from_third = 0.0; ///< max |TG| over bars 3.. after, all seeds
    int longest_wrong_run = 0;     ///< consecutive bars after with |TG| over 0.3 beat
    double detected_pickup = 0.0;
};

Figures measure(const Case& c) {
    Figures f;
    const double beat = 60.0 / (c.new_bpm > 0.0 ? c.new_bpm : c.melody.bpm);
    for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) {
        const Take r = run(c, seed);
        f.detected_pickup = r.detected_pickup;
        int wrong = 0;
        for (std::size_t k = 0; k < r.gaps.size(); ++k) {
            const double g = std::isnan(r.gaps[k]) ? 1.0 : std::abs(r.gaps[k]);
            if (k < kBarsAfter) {
                f.mean[k] += g / kSeeds;
                f.max[k] = std::max(f.max[k], g);
            }
            if (k >= 2)
                f.worst_from_third = std::max(f.worst_from_third, g);
            wrong = g > 0.3 * beat ? wrong + 1 : 0;
            f.longest_wrong_run = std::max(f.longest_wrong_run, wrong);
        }
    }
    return f;
}

std::string row(const Case& c, const Figures& f) {
    std::string s = "| " + c.name + " |";
    char cell[64];
    for (int k = 0; k < kBarsAfter; ++k) {
        std::snprintf(cell, sizeof cell, " %.1f / %.1f |", 1000.0 * f.mean[k], 1000.0 * f.max[k]);
        s += cell;
    }
    return s;
}

/// The cases' targets: from the 3rd bar after the change on within 30 ms of the human's downbeat
/// on the mean over five seeds, never more than two bars on a wrong beat (over 0.3 beat off). The
/// human's own 10 ms jitter (its onset on the downbeat, and the ones before that the tracker
/// followed) is what no follower predicts: the worst single bar over all seeds and bars from the
/// 3rd on is held under 70 ms (measured: 62 ms).
void expect_recovers(const Case& c) {
    const Figures f = measure(c);
    for (int k = 2; k < kBarsAfter; ++k)
        EXPECT_LT(f.mean[k], 0.030) << c.name << ", bar " << k + 1 << " after";
    EXPECT_LT(f.worst_from_third, 0.070) << c.name;
    EXPECT_LE(f.longest_wrong_run, 2) << c.name;
    std::cout << row(c, f) << "\n";
}

TEST(TempoFollowing, ThirtyPercentSlowerAtABarLine) {
    expect_recovers(sudden("30 % slower at a bar line (110 -> 77 BPM)", 9.0, -0.3));
}

TEST(TempoFollowing, ThirtyPercentFasterAtABarLine) {
    expect_recovers(sudden("30 % faster at a bar line (110 -> 143 BPM)", 9.0, 0.3));
}

TEST(TempoFollowing, ThirtyPercentSlowerMidBar) {
    expect_recovers(sudden("30 % slower mid-bar", 9.5, -0.3));
}

TEST(TempoFollowing, ThirtyPercentFasterMidBar) {
    expect_recovers(sudden("30 % faster mid-bar", 9.5, 0.3));
}

TEST(TempoFollowing, AFermataDoesNotLoseTheBar) {
    expect_recovers(fermata());
}

TEST(TempoFollowing, RubatoIsFollowed) {
    expect_recovers(rubato());
}

TEST(TempoFollowing, APickupSetPutsTheChordsOnTheTrueDownbeats) {
    Case c = pickup(false);
    c.human.jitter = 0.0;
    const Take r = run(c, 1);
    ASSERT_FALSE(r.gaps.empty());
    for (std::size_t k = 0; k < r.gaps.size(); ++k)
        EXPECT_LT(std::abs(r.gaps[k]), 0.003) << "bar " << k + 2;
    expect_recovers(pickup(false));
}

TEST(TempoFollowing, APickupIsDetectedFromTheLongNotesOnTheDownbeats) {
    Case c = pickup(true);
    const Take r = run(c, 1);
    EXPECT_EQ(r.detected_pickup, 1.0);
    // Found on the last beat of bar 2: from bar 3 on the chords are on the true downbeats.
    Figures f = measure(c);
    for (int k = 1; k < kBarsAfter; ++k)
        EXPECT_LT(f.mean[k], 0.030) << "bar " << k + 2;
    EXPECT_LE(f.longest_wrong_run, 1);
    std::cout << row(c, f) << "\n";
}

TEST(TempoFollowing, NoPickupIsDetectedWhereTheEvidenceIsEven) {
    // Quarter notes say nothing about the bar line: the first onset stays beat 1.
    Case c = sudden("steady scale, pickup automatic", 0.0, 0.0);
    c.first_after = 2;
    c.human.jitter = 0.0;
    c.settings.pickup_beats = -1.0;
    const Take r = run(c, 1);
    EXPECT_EQ(r.detected_pickup, 0.0);
    for (const double g : r.gaps)
        EXPECT_LT(std::abs(g), 0.001);
}

TEST(TempoFollowing, PrintsTheTable) {
    std::cout << "| case | bar 1 after | 2 | 3 | 4 | 5 | 6 |\n| --- |";
    for (int k = 0; k < kBarsAfter; ++k)
        std::cout << " --- |";
    std::cout << "\n";
    for (const Case& c :
         {sudden("30 % slower at a bar line (110 -> 77 BPM)", 9.0, -0.3),
          sudden("30 % faster at a bar line (110 -> 143 BPM)", 9.0, 0.3),
          sudden("30 % slower mid-bar", 9.5, -0.3), sudden("30 % faster mid-bar", 9.5, 0.3),
          fermata(), rubato(), pickup(false), pickup(true)}) {
        const Figures f = measure(c);
        std::cout << row(c, f) << "\n";
        RecordProperty(c.name, row(c, f));
    }
}

} // namespace
} // namespace duet::accompany

namespace duet::accompany {
namespace {

TEST(TempoFollowing, ThePickupSettingIsSanitized) {
    Settings s;
    s.pickup_beats = 1.3;
    EXPECT_EQ(sanitized(s).pickup_beats, 1.5);
    s.pickup_beats = 9.0;
    EXPECT_EQ(sanitized(s).pickup_beats, 3.5);
    s.pickup_beats = -0.2;
    EXPECT_EQ(sanitized(s).pickup_beats, -1.0);
    s.pickup_beats = std::nan("");
    EXPECT_EQ(sanitized(s).pickup_beats, 0.0);
}

} // namespace
} // namespace duet::accompany
