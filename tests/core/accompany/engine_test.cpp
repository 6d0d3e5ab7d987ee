// The accompaniment engine on melodies whose answers are worked out by hand: 120 BPM, 4/4, so a
// bar is 2 s = 96000 frames at 48 kHz, a step (sixteenth) 0.125 s; the first note at t = 1 s.
#include "accompany/engine.hpp"
#include "performance.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

using test::note_events;
using test::perform;
using test::quarter_notes;
using test::stroke_frames;

using test::kRate;

// The paper's rule: the bar's chord on every stroke (the hand-worked answers below are its).
Settings template_settings(double bpm = 120.0) {
    Settings s;
    s.tempo_bpm = bpm;
    s.model = ModelChoice::template_baseline;
    s.harmony = Harmony::bar;
    return s;
}

// Listening, the default: each stroke re-chosen from the bar heard so far.
Settings listening_settings() {
    Settings s = template_settings();
    s.harmony = Harmony::listen;
    return s;
}

std::int64_t frame(double seconds) {
    return std::llround(seconds * kRate);
}

// C E G C | C E G C | G B D G: chords C for bar 2 (from bar 1), C for bar 3, G for bar 4; every
// bar has τ = 4, so one stroke on each bar line; bar 5 follows a silent bar and rests.
const std::vector<int> kThreeBars = {60, 64, 67, 72, 60, 64, 67, 72, 67, 71, 74, 79};

TEST(Engine, StrikesEachBarLineWithThePreviousBarsChord) {
    Engine engine(kRate, template_settings(), nullptr);
    const auto run =
        perform(engine, note_events(quarter_notes(kThreeBars, 120.0), kRate), frame(14.0));
    EXPECT_EQ(stroke_frames(run.chords),
              (std::vector<std::int64_t>{frame(3.0), frame(5.0), frame(7.0)}));
    ASSERT_GE(run.reports.size(), 3u);
    EXPECT_EQ(run.reports[0].bar, 2);
    EXPECT_EQ(run.reports[0].chord, music::Chord::C);
    EXPECT_EQ(run.reports[1].chord, music::Chord::C);
    EXPECT_EQ(run.reports[2].chord, music::Chord::G);
    EXPECT_EQ(run.reports[0].pitch_variation, 4);
    EXPECT_EQ(run.reports[0].strokes, 1);
    EXPECT_EQ(run.reports[0].tokens,
              (music::BarTokens{1, 1, 1, 1, 5, 5, 5, 5, 8, 8, 8, 8, 1, 1, 1, 1}));
    EXPECT_FALSE(run.reports[3].played); // bar 5: bar 4 was silent

    // The chord notes: C3 E3 G3 on bar 2, released 20 ms before bar 3's stroke; G3 B3 D4 on bar 4.
    std::vector<test::TimedEvent> first;
    for (const auto& e : run.chords)
        if (e.frame == frame(3.0))
            first.push_back(e);
    ASSERT_EQ(first.size(), 3u);
    EXPECT_EQ(first[0].key, 48);
    EXPECT_EQ(first[1].key, 52);
    EXPECT_EQ(first[2].key, 55);
    int releases_before_bar_3 = 0;
    for (const auto& e : run.chords)
        if (!e.on() && e.frame == frame(4.98))
            ++releases_before_bar_3;
    EXPECT_EQ(releases_before_bar_3, 3);
    std::vector<int> last_keys;
    for (const auto& e : run.chords)
        if (e.on() && e.frame == frame(7.0))
            last_keys.push_back(e.key);
    EXPECT_EQ(last_keys, (std::vector<int>{55, 59, 62}));
}

TEST(Engine, EveryNoteOnGetsItsNoteOff) {
    Engine engine(kRate, template_settings(), nullptr);
    const auto run =
        perform(engine, note_events(quarter_notes(kThreeBars, 120.0), kRate), frame(14.0));
    for (const auto* stream : {&run.chords, &run.cues}) {
        std::array<int, 128> sounding{};
        for (const auto& e : *stream) {
            if (e.on()) {
                EXPECT_EQ(sounding[e.key], 0) << "key " << int(e.key) << " struck while sounding";
                ++sounding[e.key];
            } else {
                EXPECT_EQ(sounding[e.key], 1) << "key " << int(e.key) << " released twice";
                sounding[e.key] = 0;
            }
        }
        for (int k = 0; k < 128; ++k)
            EXPECT_EQ(sounding[static_cast<std::size_t>(k)], 0) << "key " << k << " left on";
    }
}

TEST(Engine, AtTheBarLineTheCueGoesOutThenAndTheChordLeadLater) {
    Settings s = template_settings();
    s.lead = 0.1;
    s.decision = DecisionMode::at_bar_line;
    Engine engine(kRate, s, nullptr);
    const auto run =
        perform(engine, note_events(quarter_notes(kThreeBars, 120.0), kRate), frame(14.0));
    EXPECT_EQ(stroke_frames(run.cues),
              (std::vector<std::int64_t>{frame(3.0), frame(5.0), frame(7.0)}));
    EXPECT_EQ(stroke_frames(run.chords),
              (std::vector<std::int64_t>{frame(3.1), frame(5.1), frame(7.1)}));
}

TEST(Engine, AnticipatingSendsTheCueLeadEarlyAndTheChordOnTheBarLine) {
    Settings s = template_settings();
    s.lead = 0.1;
    s.decision = DecisionMode::anticipate;
    Engine engine(kRate, s, nullptr);
    const auto run =
        perform(engine, note_events(quarter_notes(kThreeBars, 120.0), kRate), frame(14.0));
    EXPECT_EQ(stroke_frames(run.cues),
              (std::vector<std::int64_t>{frame(2.9), frame(4.9), frame(6.9)}));
    EXPECT_EQ(stroke_frames(run.chords),
              (std::vector<std::int64_t>{frame(3.0), frame(5.0), frame(7.0)}));
    ASSERT_GE(run.reports.size(), 3u);
    // 0.1 s before bar 2, steps 0..14 of bar 1 had ended (the 15th at 2.875 s); the last, where
    // C5 still sounds, is held.
    EXPECT_EQ(run.reports[0].steps_seen, 15);
    EXPECT_EQ(run.reports[0].tokens[15], 1);
    EXPECT_EQ(run.reports[2].chord, music::Chord::G);
}

TEST(Engine, PitchVariationSetsTheStrokes) {
    // Sixteenths C D C D ...: τ = 16, so D = 4 strokes on steps 0, 4, 8, 12 of bar 2.
    std::vector<midi::Note> notes;
    for (int i = 0; i < 16; ++i) {
        midi::Note n;
        n.pitch = i % 2 == 0 ? 60 : 62;
        n.on = 1.0 + 0.125 * i;
        n.off = n.on + 0.1;
        notes.push_back(n);
    }
    Engine engine(kRate, template_settings(), nullptr);
    const auto run = perform(engine, note_events(notes, kRate), frame(8.0));
    ASSERT_FALSE(run.reports.empty());
    EXPECT_EQ(run.reports[0].pitch_variation, 16);
    EXPECT_EQ(run.reports[0].strokes, 4);
    EXPECT_EQ(stroke_frames(run.chords),
              (std::vector<std::int64_t>{frame(3.0), frame(3.5), frame(4.0), frame(4.5)}));

    Settings fixed = template_settings();
    fixed.strokes = 2;
    Engine two(kRate, fixed, nullptr);
    const auto run2 = perform(two, note_events(notes, kRate), frame(8.0));
    EXPECT_EQ(stroke_frames(run2.chords), (std::vector<std::int64_t>{frame(3.0), frame(4.0)}));
}

TEST(Engine, ASilenceEndsThePhraseAndTheNextKeystrokeStartsBarOne) {
    auto notes = quarter_notes({60, 64, 67, 72}, 120.0, 1.0);
    const auto again = quarter_notes({67, 71, 74, 79}, 120.0, 20.0);
    notes.insert(notes.end(), again.begin(), again.end());
    Engine engine(kRate, template_settings(), nullptr);
    const auto run = perform(engine, note_events(notes, kRate), frame(30.0));
    EXPECT_EQ(stroke_frames(run.chords), (std::vector<std::int64_t>{frame(3.0), frame(22.0)}));
    std::vector<int> bars;
    for (const auto& r : run.reports)
        bars.push_back(r.bar);
    EXPECT_EQ(bars, (std::vector<int>{2, 3, 2, 3}));
    EXPECT_EQ(run.reports[2].chord, music::Chord::G);
    // Between the phrases the engine is idle.
    EXPECT_EQ(run.status[static_cast<std::size_t>(frame(15.0) / 64)].bar, 0);
}

TEST(Engine, TheKeyTransposesTheMelodyIntoCAndTheChordsBack) {
    // The three bars a fifth up, in G: the model sees C C G and the chords come out G G D.
    std::vector<int> in_g;
    for (int p : kThreeBars)
        in_g.push_back(p + 7);
    Settings s = template_settings();
    s.key = music::Key{7, false};
    Engine engine(kRate, s, nullptr);
    const auto run = perform(engine, note_events(quarter_notes(in_g, 120.0), kRate), frame(14.0));
    ASSERT_GE(run.reports.size(), 3u);
    EXPECT_EQ(run.reports[0].chord, music::Chord::C);
    EXPECT_EQ(run.reports[2].chord, music::Chord::G);
    // G major's shift into C is +5, so C3 voicing 48 52 55 comes back as 43 47 50 (G2 B2 D3).
    EXPECT_EQ(run.reports[0].keys, (std::array<std::uint8_t, 3>{43, 47, 50}));
}

TEST(Engine, FollowsTheHumansDynamicsWhenAsked) {
    auto notes = quarter_notes(kThreeBars, 120.0);
    for (std::size_t i = 0; i < 4; ++i)
        notes[i].velocity = static_cast<std::uint8_t>(40 + 20 * i); // 40 60 80 100: mean 70
    Settings s = template_settings();
    s.velocity = 0;
    Engine engine(kRate, s, nullptr);
    const auto run = perform(engine, note_events(notes, kRate), frame(6.0));
    ASSERT_FALSE(run.reports.empty());
    EXPECT_EQ(run.reports[0].velocity, 70);
    EXPECT_EQ(run.chords.front().velocity, 70);
}

TEST(Engine, PanicReleasesEverythingAtOnce) {
    Engine engine(kRate, template_settings(), nullptr);
    // Bar 1 and the downbeat of bar 2; at 3.5 s the first chord sounds.
    const std::vector<int> five(kThreeBars.begin(), kThreeBars.begin() + 5);
    const auto run = perform(engine, note_events(quarter_notes(five, 120.0), kRate), frame(3.5));
    ASSERT_EQ(stroke_frames(run.chords).size(), 1u);
    engine.panic();
    engine.process(64, {});
    int offs = 0;
    for (const auto& m : engine.chords()) {
        EXPECT_EQ(m.bytes[0] & 0xF0, 0x80);
        EXPECT_EQ(m.frame, 0u);
        ++offs;
    }
    EXPECT_EQ(offs, 3);
    EXPECT_EQ(engine.status().bar, 0);
}

TEST(Engine, AbsurdSettingsAreBroughtIntoRange) {
    Settings s;
    s.tempo_bpm = std::nan("");
    s.beats_per_bar = 1000;
    s.lead = -5;
    s.octave = 99;
    s.velocity = 1000;
    s.channel = -3;
    s.strokes = 3;
    s.phrase_end_bars = 1e9;
    s.key = music::Key{40, false};
    const Settings c = sanitized(s);
    EXPECT_EQ(c.tempo_bpm, 90.0);
    EXPECT_EQ(c.beats_per_bar, 12);
    EXPECT_EQ(c.lead, 0.0);
    EXPECT_EQ(c.octave, 7);
    EXPECT_EQ(c.velocity, 127);
    EXPECT_EQ(c.channel, 0);
    EXPECT_EQ(c.strokes, 4);
    EXPECT_EQ(c.phrase_end_bars, 16.0);
    EXPECT_FALSE(c.key.has_value());
    EXPECT_THROW(Engine(0.0, s, nullptr), std::invalid_argument);
}

} // namespace
} // namespace duet::accompany

namespace duet::accompany {
namespace {

TEST(Engine, AnticipatingTheCueStreamIsTheChordStreamLeadEarlierAtAnyPeriod) {
    // Every event of cue_out is the chord_out event 4800 frames (0.1 s) earlier, whatever the
    // period and wherever the take starts in it (a start 640 frames into a 1024-frame period puts
    // the last cue release and the next decision in one period).
    for (const std::uint32_t period : {64u, 256u, 1024u}) {
        for (const double start : {1.0, 47744.0 / kRate}) {
            Settings s = template_settings();
            s.lead = 0.1;
            s.decision = DecisionMode::anticipate;
            Engine engine(kRate, s, nullptr);
            const auto run =
                perform(engine, note_events(quarter_notes(kThreeBars, 120.0, start), kRate),
                        frame(20.0), period);
            ASSERT_EQ(run.cues.size(), run.chords.size());
            ASSERT_EQ(run.chords.size(), 18u);
            for (std::size_t i = 0; i < run.chords.size(); ++i) {
                EXPECT_EQ(run.cues[i].frame, run.chords[i].frame - 4800)
                    << "period " << period << " event " << i;
                EXPECT_EQ(run.cues[i].status, run.chords[i].status);
                EXPECT_EQ(run.cues[i].key, run.chords[i].key);
            }
        }
    }
}

// A stroke committed a second ahead is retimed as the human slows: quarter notes at 120 BPM for
// two bars, then at 100 BPM (beats of 0.6 s), so bar 4's downbeat comes at 1 + 8 · 0.5 + 4 · 0.6
// = 7.4 s, not the 7.0 s the first tempo puts it at (a second before it, the tracker has heard
// three of the slower beats, and puts it at 7.35 s). Each retime names the stroke by the time its
// cue promised (the cue's frame plus the lead), and the last one leaves it nearer the human's
// downbeat than its commit did; chords_out keeps the committed time.
TEST(Engine, AStrokeCuedAheadIsRetimedTowardsTheBeatAsTheHumanSlows) {
    Settings s = template_settings();
    s.lead = 1.0;
    s.decision = DecisionMode::anticipate;
    Engine engine(kRate, s, nullptr);
    std::vector<midi::Note> notes;
    const std::vector<int> bar = {60, 64, 67, 72};
    double t = 1.0;
    for (int b = 0; b < 5; ++b)
        for (int i = 0; i < 4; ++i) {
            const double beat = b < 2 ? 0.5 : 0.6;
            midi::Note n;
            n.pitch = static_cast<std::uint8_t>(bar[static_cast<std::size_t>(i)]);
            n.velocity = 90;
            n.on = t;
            n.off = t + 0.9 * beat;
            notes.push_back(n);
            t += beat;
        }
    const auto run = perform(engine, note_events(notes, kRate), frame(16.0));
    const std::vector<std::int64_t> cued = stroke_frames(run.cues);
    const std::vector<std::int64_t> struck = stroke_frames(run.chords);
    ASSERT_EQ(cued.size(), struck.size());
    ASSERT_FALSE(run.retimes.empty());
    EXPECT_EQ(engine.retimes(), run.retimes.size());
    EXPECT_EQ(engine.retimes_dropped(), 0u);
    // Follow each stroke through its retimes, as the robot does.
    std::vector<double> promised;
    for (std::int64_t c : cued)
        promised.push_back(static_cast<double>(c) / kRate + 1.0);
    for (const test::TimedRetime& r : run.retimes) {
        const double at = static_cast<double>(r.frame) / kRate;
        const auto named = std::find_if(promised.begin(), promised.end(), [&](double p) {
            return std::abs(p - (at + r.retime.from)) <= 0.001;
        });
        ASSERT_NE(named, promised.end()) << "a retime at " << at << " s names no stroke";
        EXPECT_GT(*named, at) << "a stroke retimed after it sounded";
        *named = at + r.retime.to;
    }
    // chords_out: the committed times, the lead after each cue.
    for (std::size_t i = 0; i < cued.size(); ++i)
        EXPECT_EQ(struck[i], cued[i] + 48000);
    // Bar 4's stroke: committed towards 7.0 s, retimed towards 7.4 s.
    const auto bar_4 =
        std::min_element(cued.begin(), cued.end(), [](std::int64_t a, std::int64_t b) {
            return std::abs(a / kRate + 1.0 - 7.4) < std::abs(b / kRate + 1.0 - 7.4);
        });
    const std::size_t i = static_cast<std::size_t>(bar_4 - cued.begin());
    const double committed = static_cast<double>(struck[i]) / kRate;
    EXPECT_GT(7.4 - committed, 0.02) << "committed " << committed << " s";
    EXPECT_LT(std::abs(promised[i] - 7.4), 0.5 * std::abs(committed - 7.4))
        << "committed " << committed << " s, retimed to " << promised[i] << " s";

    // At the bar line the chord sounds `lead` after its beat by design: nothing is retimed.
    s.decision = DecisionMode::at_bar_line;
    Engine at_line(kRate, s, nullptr);
    const auto paper = perform(at_line, note_events(notes, kRate), frame(16.0));
    EXPECT_FALSE(stroke_frames(paper.cues).empty());
    EXPECT_TRUE(paper.retimes.empty());
    EXPECT_EQ(at_line.retimes(), 0u);
}

} // namespace
} // namespace duet::accompany

namespace duet::accompany {
namespace {

/// The keys struck at `at`.
std::vector<int> keys_at(const std::vector<test::TimedEvent>& events, std::int64_t at) {
    std::vector<int> keys;
    for (const auto& e : events)
        if (e.on() && e.frame == at)
            keys.push_back(e.key);
    return keys;
}

// C E G C | A A A A: bar 2's chord is C (heard in bar 1, and the template's pick from it) when
// its downbeat A comes 20 ms late, after the downbeat stroke. Its first sixteenth is then an A,
// which C does not hold: seven times likelier under a chord that holds it (α/3 against
// (1 - α)/9), so after it the chooser's belief has left C for the chords holding A, and a
// corrective stroke sounds on the very next sixteenth, step 1 (about 3.125 s). The paper's rule
// keeps C for the whole bar.
const std::vector<int> kClash = {60, 64, 67, 72, 69, 69, 69, 69};

std::vector<midi::Note> late_downbeat() {
    auto notes = quarter_notes(kClash, 120.0);
    notes[4].on += 0.02;
    return notes;
}

TEST(Listening, ACorrectiveStrokeFollowsAClashOnTheNextSixteenth) {
    Engine engine(kRate, listening_settings(), nullptr);
    const auto run = perform(engine, note_events(late_downbeat(), kRate), frame(10.0));
    const auto strokes = stroke_frames(run.chords);
    ASSERT_GE(strokes.size(), 2u);
    EXPECT_EQ(strokes[0], frame(3.0));
    EXPECT_EQ(keys_at(run.chords, frame(3.0)), (std::vector<int>{48, 52, 55})); // C
    // The next sixteenth of the tracked beat: the late A moves the tracker's grid a little later.
    EXPECT_GE(strokes[1], frame(3.125));
    EXPECT_LT(strokes[1], frame(3.2));
    const auto corrected = keys_at(run.chords, strokes[1]);
    EXPECT_NE(std::find(corrected.begin(), corrected.end(), 57), corrected.end()); // A3
    EXPECT_EQ(engine.corrections(), 1u);
    EXPECT_EQ(engine.chords_rechosen(), 1u);
    // C is released before the correction sounds: never two chords at once.
    int sounding = 0, most = 0;
    for (const auto& e : run.chords) {
        sounding += e.on() ? 1 : -1;
        most = std::max(most, sounding);
    }
    EXPECT_EQ(most, 3);
    EXPECT_EQ(sounding, 0);

    Engine paper(kRate, template_settings(), nullptr);
    const auto bar = perform(paper, note_events(late_downbeat(), kRate), frame(10.0));
    const auto paper_strokes = stroke_frames(bar.chords);
    ASSERT_GE(paper_strokes.size(), 1u);
    EXPECT_EQ(paper_strokes[0], frame(3.0));
    // Nothing more within bar 2 (the late A moves the tracked bar line by a few milliseconds).
    EXPECT_TRUE(paper_strokes.size() == 1 || paper_strokes[1] >= frame(4.95));
    EXPECT_EQ(paper.corrections(), 0u);
}

// The same A on time: it has sounded when the downbeat stroke is committed, so the downbeat's
// chord already holds it, and nothing needs correcting.
TEST(Listening, ADownbeatNoteAlreadyHeardChoosesTheDownbeatChord) {
    Engine engine(kRate, listening_settings(), nullptr);
    const auto run = perform(engine, note_events(quarter_notes(kClash, 120.0), kRate), frame(10.0));
    const auto strokes = stroke_frames(run.chords);
    ASSERT_GE(strokes.size(), 1u);
    EXPECT_EQ(strokes[0], frame(3.0));
    const auto keys = keys_at(run.chords, frame(3.0));
    EXPECT_NE(std::find(keys.begin(), keys.end(), 57), keys.end()); // A3
    EXPECT_EQ(engine.corrections(), 0u);
}

TEST(Listening, AHarmonyThatFitsIsNotStruckAgain) {
    // C E G C | C E G C: bar 2 sounds C under C E G C; nothing calls for another chord.
    Engine engine(kRate, listening_settings(), nullptr);
    const auto run =
        perform(engine, note_events(quarter_notes({60, 64, 67, 72, 60, 64, 67, 72}, 120.0), kRate),
                frame(10.0));
    EXPECT_EQ(stroke_frames(run.chords), (std::vector<std::int64_t>{frame(3.0), frame(5.0)}));
    EXPECT_EQ(engine.corrections(), 0u);
}

TEST(Listening, TheDownbeatWindowWaitsForTheHumansNoteAndFitsIt) {
    // Bar 2's A comes 15 ms late. With a 40 ms window the downbeat stroke waits for it and
    // strikes a chord holding A at once (the chooser hears the note as one sixteenth).
    auto notes = quarter_notes(kClash, 120.0);
    notes[4].on += 0.015;
    Settings s = listening_settings();
    s.downbeat_window = 0.04;
    Engine engine(kRate, s, nullptr);
    const auto run = perform(engine, note_events(notes, kRate), frame(10.0));
    const auto strokes = stroke_frames(run.chords);
    ASSERT_GE(strokes.size(), 1u);
    EXPECT_EQ(strokes[0], frame(3.015));
    const auto keys = keys_at(run.chords, frame(3.015));
    EXPECT_NE(std::find(keys.begin(), keys.end(), 57), keys.end());

    // No note on the downbeat: the stroke waits the whole window, then plays the model's chord.
    auto rest = quarter_notes({60, 64, 67, 72, 69, 69, 69}, 120.0);
    for (auto& n : rest)
        if (n.on > 2.9) {
            n.on += 0.5;
            n.off += 0.5;
        }
    Engine waiting(kRate, s, nullptr);
    const auto late = perform(waiting, note_events(rest, kRate), frame(10.0));
    ASSERT_GE(stroke_frames(late.chords).size(), 1u);
    EXPECT_EQ(stroke_frames(late.chords)[0], frame(3.04));
}

} // namespace
} // namespace duet::accompany
