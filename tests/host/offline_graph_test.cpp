// duet::host::OfflineGraph, the offline backend: the project's plugins run period by period from
// a simulated clock, connected as on JACK. The accompanist plays accompanist_take.hpp's take and
// must answer with the chords worked out there at the same frames as on jackd
// (instance_play_test.cpp); the robot, free-wheeling, strikes them on the simulated arm, the same
// every time; the meter measures the bars from the host's clock.
#include "accompanist_take.hpp"
#include "bar_message_reader.hpp"
#include "host/host_error.hpp"
#include "host/offline_graph.hpp"
#include "host/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <lv2/midi/midi.h>

namespace duet::host::test {
namespace {

namespace take = duet::test::accompanist_take;
using take::Event;
using ::testing::HasSubstr;

constexpr const char* accompanist_uri = "http://duet-music.org/plugins/accompanist";
constexpr const char* robot_uri = "http://duet-music.org/plugins/robot";
constexpr const char* meter_uri = "http://duet-music.org/plugins/meter";
constexpr std::uint32_t block = 256;
constexpr std::int64_t first = 48000; // the melody's first note, 1 s in

std::vector<AtomEvent> melody(World& world) {
    const LV2_URID midi = world.urids().map(LV2_MIDI__MidiEvent);
    std::vector<AtomEvent> events;
    for (const Event& e : take::melody(first))
        events.push_back({e.frame, midi, {e.bytes.begin(), e.bytes.end()}});
    return events;
}

std::vector<Event> midi_of(const std::vector<AtomEvent>& recorded) {
    std::vector<Event> events;
    for (const AtomEvent& e : recorded) {
        Event out{e.frame, {}};
        std::copy_n(e.body.begin(), std::min<std::size_t>(3, e.body.size()), out.bytes.begin());
        events.push_back(out);
    }
    return events;
}

std::vector<Event> note_ons(const std::vector<Event>& events) {
    std::vector<Event> ons;
    std::copy_if(events.begin(), events.end(), std::back_inserter(ons),
                 [](const Event& e) { return e.on(); });
    return ons;
}

/// The accompanist as instance_play_test.cpp sets it: the template model, the take's tempo, the
/// paper's rule, anticipating by `lead` s.
void set_up_accompanist(Instance& accompanist, float lead) {
    accompanist.set_control("model", 1.0f);
    accompanist.set_control("tempo", take::tempo_bpm);
    accompanist.set_control("lead", lead);
    accompanist.set_control("anticipate", 1.0f);
    accompanist.set_control("listen", 0.0f);
}

class OfflineGraphTest : public ::testing::Test {
protected:
    World world;
};

TEST_F(OfflineGraphTest, TheAccompanistAnswersWithTheTakesChordsAtTheirFrames) {
    OfflineGraph graph(world, take::sample_rate, block);
    Instance& accompanist = graph.add_plugin(accompanist_uri, "Duet Accompanist");
    set_up_accompanist(accompanist, 0.1f);
    graph.add_source("Duet Player:midi_out", melody(world));
    graph.connect("Duet Player:midi_out", "Duet Accompanist:melody_in");
    graph.record("Duet Accompanist:chords_out");
    graph.record("Duet Accompanist:cue_out");
    graph.run(first + 6 * take::bar);

    // What the JACK test expects of the same take, relative to its first note.
    const std::vector<Event> expected = take::chords(first);
    ASSERT_EQ(expected.size(), 18u);
    EXPECT_EQ(midi_of(graph.recorded("Duet Accompanist:chords_out")), expected);
    EXPECT_EQ(midi_of(graph.recorded("Duet Accompanist:cue_out")),
              take::with_lead(take::shifted(expected, -4800), 100));
    EXPECT_EQ(accompanist.midi_dropped(), 0u);
    EXPECT_EQ(accompanist.skipped_periods(), 0u);
    EXPECT_EQ(graph.clock() % block, 0);
    EXPECT_EQ(accompanist.control("bar"), 0.0f) << "the phrase has ended";
}

// The graph runs a plugin after what feeds it, whatever the order they were added in: the robot,
// added first, still gets each cue in the period the accompanist wrote it.
struct ArmTake {
    std::vector<Event> chords, keys;
    float required_lead = 0.0f;
    float late_cues = 0.0f, cues = 0.0f;
};

ArmTake play_through_the_arm(World& world) {
    OfflineGraph graph(world, take::sample_rate, block);
    Instance& robot = graph.add_plugin(robot_uri, "Duet Robot");
    Instance& accompanist = graph.add_plugin(accompanist_uri, "Duet Accompanist");
    graph.connect("Duet Accompanist:cue_out", "Duet Robot:cue_in");
    graph.record("Duet Accompanist:chords_out");
    graph.record("Duet Robot:keys_out");
    // The arm measures its lead; the accompanist then anticipates by it, to the ms above.
    graph.run(block * 8);
    ArmTake played;
    played.required_lead = robot.control("lead");
    const float lead = std::ceil(played.required_lead * 1000.0f) / 1000.0f;
    set_up_accompanist(accompanist, lead);
    std::vector<AtomEvent> events = melody(world);
    for (AtomEvent& e : events)
        e.frame += graph.clock();
    graph.add_source("Duet Player:midi_out", std::move(events));
    graph.connect("Duet Player:midi_out", "Duet Accompanist:melody_in");
    const std::int64_t start = graph.clock();
    graph.run(first + 6 * take::bar);
    played.chords = take::shifted(midi_of(graph.recorded("Duet Accompanist:chords_out")), -start);
    played.keys = take::shifted(midi_of(graph.recorded("Duet Robot:keys_out")), -start);
    played.late_cues = robot.control("late_cues");
    played.cues = robot.control("cues");
    return played;
}

TEST_F(OfflineGraphTest, TheFreeWheelingArmStrikesTheChordsWhenTheySoundTheSameEveryTime) {
    const ArmTake played = play_through_the_arm(world);
    ASSERT_GT(played.required_lead, 0.2f) << "the arm reports the lead it needs";
    EXPECT_EQ(played.cues, 3.0f);
    EXPECT_EQ(played.late_cues, 0.0f);
    const std::vector<Event> chord_ons = note_ons(played.chords);
    const std::vector<Event> key_ons = note_ons(played.keys);
    ASSERT_EQ(chord_ons.size(), 9u);
    ASSERT_EQ(key_ons.size(), 9u) << ::testing::PrintToString(played.keys);
    // Each chord the arm strikes sounds with the accompanist's, within a control cycle (8 ms),
    // in the arm's own octave.
    for (std::size_t i = 0; i < chord_ons.size(); i += 3) {
        std::vector<int> chord, keys;
        for (std::size_t k = i; k < i + 3; ++k) {
            chord.push_back(chord_ons[k].bytes[1] % 12);
            keys.push_back(key_ons[k].bytes[1] % 12);
            EXPECT_NEAR(static_cast<double>(key_ons[k].frame),
                        static_cast<double>(chord_ons[k].frame), 0.008 * take::sample_rate)
                << "key " << int(key_ons[k].bytes[1]);
        }
        std::sort(keys.begin(), keys.end());
        std::sort(chord.begin(), chord.end());
        EXPECT_EQ(keys, chord);
    }
    const ArmTake again = play_through_the_arm(world);
    EXPECT_EQ(again.keys, played.keys) << "free-wheeling, the arm comes out the same every time";
    EXPECT_EQ(again.chords, played.chords);
}

// The meter, fed the melody and the chords, measures each bar from the host's clock, its lines
// on the human's first note and every 2 s after: bars 2 and 3 have both heavy beats, on the same
// frames (the chords are on the bar lines), so TG 0; bar 4's chord sounds after the melody has
// ended, and bar 1 has none.
TEST_F(OfflineGraphTest, TheMeterMeasuresTheBarsOnTheHostsClock) {
    OfflineGraph graph(world, take::sample_rate, block);
    Instance& accompanist = graph.add_plugin(accompanist_uri, "Duet Accompanist");
    Instance& meter = graph.add_plugin(meter_uri, "Duet Meter");
    set_up_accompanist(accompanist, 0.0f);
    meter.set_control("tempo", take::tempo_bpm);
    meter.set_control("grid", 1.0f); // steady: the take keeps the tempo
    graph.add_source("Duet Player:midi_out", melody(world));
    graph.connect("Duet Player:midi_out", "Duet Accompanist:melody_in");
    graph.connect("Duet Player:midi_out", "Duet Meter:human_in");
    graph.connect("Duet Accompanist:chords_out", "Duet Meter:partner_in");
    graph.record("Duet Meter:notify");
    graph.run(first + 6 * take::bar);

    const plugins::meter::BarMessageReader reader(
        [this](const char* uri) { return world.urids().map(uri); });
    std::vector<plugins::meter::BarMessage> messages;
    for (const AtomEvent& e : graph.recorded("Duet Meter:notify")) {
        std::string problem;
        const auto message = reader.read(e.frame, e.type, e.body.data(),
                                         static_cast<std::uint32_t>(e.body.size()), problem);
        ASSERT_TRUE(message) << problem;
        messages.push_back(*message);
    }
    const std::vector<plugins::meter::BarMessage> bars = plugins::meter::latest_per_bar(messages);
    ASSERT_EQ(bars.size(), 4u);
    for (std::size_t b = 0; b < bars.size(); ++b) {
        EXPECT_EQ(bars[b].number, static_cast<std::int64_t>(b + 1));
        EXPECT_NEAR(bars[b].line.value_or(-1.0), 1.0 + 2.0 * static_cast<double>(b), 1e-9);
        EXPECT_EQ(bars[b].time_gap.has_value(), b == 1 || b == 2) << "bar " << b + 1;
        if (bars[b].time_gap) {
            EXPECT_NEAR(*bars[b].time_gap, 0.0, 1e-9) << "bar " << b + 1;
        }
    }
    EXPECT_FALSE(bars[0].partner_beat);
    EXPECT_FALSE(bars[3].human_beat);
    EXPECT_EQ(meter.control("bars_measured"), 2.0f);
}

TEST_F(OfflineGraphTest, SaysWhichPortIsWrong) {
    OfflineGraph graph(world, take::sample_rate, block);
    graph.add_plugin(accompanist_uri, "Duet Accompanist");
    graph.add_plugin(meter_uri, "Duet Meter");
    graph.add_source("Duet Player:midi_out", {});
    EXPECT_TRUE(graph.has_port("Duet Meter:human_in"));
    EXPECT_FALSE(graph.has_port("Duet Meter:tempo")) << "a control port is no graph port";
    try {
        graph.connect("Duet Player:midi_out", "Duet Meter:nothing");
        FAIL();
    } catch (const HostError& e) {
        EXPECT_THAT(e.what(), HasSubstr("no port 'Duet Meter:nothing'"));
    }
    EXPECT_THROW(graph.connect("Duet Meter:human_in", "Duet Accompanist:melody_in"), HostError)
        << "an input is no source";
    EXPECT_THROW(graph.connect("Duet Accompanist:chords_out", "Duet Meter:notify"), HostError)
        << "an output is no destination";
    EXPECT_THROW(graph.add_plugin(meter_uri, "Duet Meter"), HostError) << "the name is taken";
    EXPECT_THROW(graph.record("Duet Meter:human_in"), HostError);
    graph.connect("Duet Player:midi_out", "Duet Meter:human_in");
    graph.connect("Duet Player:midi_out", "Duet Meter:human_in"); // once only
    EXPECT_EQ(graph.connections().size(), 1u);
    // A plugin's output beside the source into the same input: both feed it.
    graph.connect("Duet Accompanist:chords_out", "Duet Meter:human_in");
    graph.connect("Duet Accompanist:chords_out", "Duet Meter:human_in");
    EXPECT_EQ(graph.connections().size(), 2u);
    EXPECT_TRUE(graph.connected("Duet Accompanist:chords_out", "Duet Meter:human_in"));
    graph.disconnect("Duet Player:midi_out", "Duet Meter:human_in");
    graph.disconnect("Duet Accompanist:chords_out", "Duet Meter:human_in");
    EXPECT_TRUE(graph.connections().empty());
}

} // namespace
} // namespace duet::host::test
