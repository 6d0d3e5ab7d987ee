// The Duet Accompanist as a musician would run it outside Duet: a private jackd (dummy backend,
// 48 kHz, 1024-frame periods), jalv hosting the accompanist from the build tree as JACK client
// "Duet Accompanist", Duet's MidiPlayer playing the melody of accompanist_take.hpp (or a bundled
// melody as a human might play it) into Duet Accompanist:melody_in, and MidiRecorders recording
// chords_out and cue_out.
#include "accompanist_take.hpp"
#include "accompanist_uris.hpp"
#include "accompany/engine.hpp"
#include "accompany/humanize.hpp"
#include "accompany/offline.hpp"
#include "clean_takes.hpp"
#include "jack/midi_player.hpp"
#include "jack/midi_recorder.hpp"
#include "jalv_process.hpp"
#include "midi/midi_file.hpp"
#include "model/lstm_chord_model.hpp"
#include "support/eventually.hpp"
#include "support/jack_server.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::test {
namespace {

namespace accompanist = plugins::accompanist;
namespace symbols = plugins::accompanist::symbols;
namespace take = accompanist_take;
using namespace std::chrono_literals;
using take::Event;

// Unique to this test process: tests run side by side on their own servers, and JACK 2 names a
// client's socket after the client, not the server (tests/CMakeLists.txt).
const std::string client = "Duet Accompanist " + std::to_string(::getpid());
// The cue lead: 0.1 s = 4800 frames, anticipated (the chords sound on the bar lines).
constexpr std::int64_t lead = 4800;

std::string port(const char* symbol) {
    return client + ":" + symbol;
}

// The melody for the player: frame offsets from its first note-on.
std::vector<jack::MidiEvent> melody() {
    std::vector<jack::MidiEvent> events;
    for (const Event& e : take::melody(0))
        events.push_back({static_cast<std::uint32_t>(e.frame), 3, e.bytes});
    return events;
}

// What a recorder got, with frames relative to the melody's first note-on at `start`.
std::vector<Event> relative(const std::vector<jack::MidiEvent>& recorded, jack_nframes_t start) {
    std::vector<Event> events;
    for (const jack::MidiEvent& m : recorded)
        events.push_back({static_cast<std::int64_t>(m.frame) - static_cast<std::int64_t>(start),
                          {m.bytes[0], m.bytes[1], m.bytes[2]}});
    return events;
}

const std::vector<std::string> outputs = {symbols::bar,   symbols::tracked_tempo,
                                          symbols::chord, symbols::next_chord,
                                          symbols::ck,    symbols::lstm_loaded};

JalvProcess::Options jalv_options(const std::string& server) {
    JalvProcess::Options options;
    options.plugin_uri = accompanist::uris::plugin;
    options.client_name = client;
    options.server = server;
    options.lv2_path = binary_dir() / "lv2";
    // listen=0: the take's chords are worked by hand for the paper's rule.
    options.controls = {"tempo=120", "model=1", "lead=0.1", "anticipate=1", "listen=0"};
    options.preload = DUET_JALV_PRELOAD;
    return options;
}

// Periods of 1024 frames, as in meter_jalv_test.cpp: the machine that runs the tests is shared
// and loaded, and longer periods leave the clients more room before an xrun.
JackServer::Options server_options() {
    JackServer::Options options;
    options.period = 1024;
    return options;
}

class AccompanistUnderJalv : public ::testing::Test {
protected:
    JackServer server{server_options()};
    JalvProcess jalv{jalv_options(server.name())};
    jack::MidiPlayer player{melody(), server.client_name("player"), server.name()};
    jack::MidiRecorder chords{4096, server.client_name("chords"), server.name()};
    jack::MidiRecorder cues{4096, server.client_name("cues"), server.name()};

    float output(const std::string& symbol) { return jalv.monitors(outputs).at(symbol); }
};

// The take of accompanist_take.hpp, with the template (model=1), tempo prior 120, cue lead 0.1 s
// anticipated. Expected, with frames relative to the melody's first note-on:
//   chords_out: C3 E3 G3 at 96000 and 192000, G3 B3 D4 at 288000, each released 960 frames
//     before the next bar line: 18 events, exactly take::chords(0);
//   cue_out: the same 18 events, each 4800 frames earlier, each chord after its lead (100 ms as
//     controllers 16 and 48).
// No period of latency is allowed for: JACK 2 runs a cycle's clients in the order of their
// connections (player, then jalv, then the recorders), each reading what the one before it wrote
// in the same cycle, and jalv runs the plugin once per cycle over the whole period, keeping every
// event's offset within it. So the frames must be exactly those the plugin computes.
TEST_F(AccompanistUnderJalv, PlaysTheChordsOfAMelodyFedThroughJack) {
    player.client().connect(player.port_name(), port(symbols::melody_in));
    chords.client().connect(port(symbols::chords_out), chords.port_name());
    cues.client().connect(port(symbols::cue_out), cues.port_name());
    ASSERT_TRUE(eventually([&] {
        return player.client().connected(player.port_name(), port(symbols::melody_in)) &&
               chords.client().connected(port(symbols::chords_out), chords.port_name()) &&
               cues.client().connected(port(symbols::cue_out), cues.port_name());
    }));
    EXPECT_EQ(output(symbols::lstm_loaded), 1.0f) << "the bundle's model did not load:\n"
                                                  << jalv.output();

    // JACK keeps time sample-accurately only in periods without xruns; a take that overlapped
    // one is played again, once the accompanist has ended the phrase.
    const duet::test::CleanTakeBudget budget;
    int attempts = 0;
    bool clean = false;
    jack_nframes_t start = 0;
    std::vector<jack::MidiEvent> chord_events, cue_events;
    for (; !clean && budget.another(attempts); ++attempts) {
        ASSERT_TRUE(eventually([&] { return output(symbols::bar) == 0.0f; }, 30s)) << jalv.output();
        chords.drain();
        cues.drain();
        const std::size_t xruns = player.client().xruns();
        const std::size_t late = player.late_events();
        start = player.client().frame_time() + 48000;
        player.start_at(start);
        ASSERT_TRUE(
            eventually([&] { return player.start_frame() == start && player.finished(); }, 30s));
        // The phrase ends two bars (4 s) after the last note-off, after the last chord's
        // release; jalv reports bar 0 again from then on.
        ASSERT_TRUE(eventually([&] { return output(symbols::bar) == 0.0f; }, 30s)) << jalv.output();
        chord_events = chords.drain();
        cue_events = cues.drain();
        clean = player.client().xruns() == xruns && player.late_events() == late;
    }
    ASSERT_TRUE(clean) << "every one of " << attempts << " takes overlapped an xrun";
    SCOPED_TRACE("jalv's output:\n" + jalv.output());

    EXPECT_EQ(chords.overflowed() + cues.overflowed(), 0u);
    const std::vector<Event> expected = take::chords(0);
    ASSERT_EQ(expected.size(), 18u);
    EXPECT_EQ(relative(chord_events, start), expected);
    EXPECT_EQ(relative(cue_events, start), take::with_lead(take::shifted(expected, -lead), 100));

    EXPECT_EQ(jalv.stop(), "exited with status 0");
}

// A bundled melody as a human might play it: its notes humanized (tempo swinging ±20 % over
// 8 bars, onsets jittered by 15 ms, seed 1), as MIDI messages with frames from its first note-on.
struct HumanTake {
    double bpm = 0.0; ///< the file's (first) tempo
    std::vector<Event> messages;
};

HumanTake human_take(const std::string& name) {
    const midi::Sequence sequence = midi::read_file(resource("melodies") / (name + ".mid"));
    const midi::Track* track = sequence.find_track("melody");
    for (const midi::Track& t : sequence.tracks)
        if (track == nullptr || track->notes.empty())
            track = &t;
    if (track == nullptr || track->notes.empty())
        throw std::runtime_error(name + ".mid has no notes");
    HumanTake human;
    human.bpm = sequence.tempo_map.front().bpm;
    accompany::HumanizeOptions options;
    options.drift = 0.2;
    options.drift_period_bars = 8.0;
    options.jitter = 0.015;
    options.seed = 1;
    options.bpm = human.bpm;
    options.beats_per_bar = 4;
    const std::vector<accompany::TimedMessage> messages =
        accompany::to_messages(accompany::humanize(track->notes, options), take::sample_rate);
    std::optional<std::int64_t> first;
    for (const accompany::TimedMessage& m : messages)
        if ((m.message.bytes[0] & 0xF0) == 0x90 && m.message.bytes[2] > 0 && !first)
            first = m.frame;
    if (!first)
        throw std::runtime_error(name + ".mid has no note-on");
    for (const accompany::TimedMessage& m : messages)
        human.messages.push_back({m.frame - *first, m.message.bytes});
    return human;
}

// The player starts each take at a period's first frame and its melody this many frames later:
// 0.5 s and an odd offset into a period, known exactly, for the offline run to reproduce.
constexpr std::int64_t lead_in = 24000 + 317;
constexpr std::uint32_t period = 1024;

std::vector<jack::MidiEvent> player_events(const HumanTake& human) {
    std::vector<jack::MidiEvent> events;
    for (const Event& e : human.messages)
        events.push_back({static_cast<std::uint32_t>(e.frame + lead_in), 3, e.bytes});
    return events;
}

std::string decimal(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

// The LSTM (model=0), the file's tempo as the prior, a 0.1 s cue lead, anticipated; every other
// control at its default.
JalvProcess::Options human_jalv_options(const std::string& server, double bpm) {
    JalvProcess::Options options = jalv_options(server);
    options.controls = {"tempo=" + decimal(bpm), "model=0", "lead=0.1", "anticipate=1"};
    return options;
}

// The same settings as accompany::Settings, as the plugin converts them from its float controls.
accompany::Settings human_settings(double bpm) {
    accompany::Settings settings;
    settings.tempo_bpm = static_cast<double>(static_cast<float>(bpm));
    settings.model = accompany::ModelChoice::lstm;
    settings.lead = 0.1;
    settings.decision = accompany::DecisionMode::anticipate;
    return accompany::sanitized(settings);
}

JackServer::Options human_server_options() {
    JackServer::Options options = server_options();
    options.period = period;
    return options;
}

// Each bundled melody, humanized, under jalv: one server, jalv, player and chord recorder each.
class HumanMelodyUnderJalv : public ::testing::TestWithParam<const char*> {
protected:
    HumanTake human = human_take(GetParam());
    JackServer server{human_server_options()};
    JalvProcess jalv{human_jalv_options(server.name(), human.bpm)};
    jack::MidiPlayer player{player_events(human), server.client_name("player"), server.name()};
    jack::MidiRecorder chords{4096, server.client_name("chords"), server.name()};

    float output(const std::string& symbol) { return jalv.monitors(outputs).at(symbol); }
};

// The melody played through JACK brings, frame for frame from its first note-on, the chords
// accompany::Engine writes offline for the same input frames in the same 1024-frame periods with
// the same settings and model file: the live plugin is the offline engine. Every chord note-on is
// released. And per bar, the first stroke's distance to the human's nearest onset (within 0.4 of
// the tracked beat) is printed: a sanity bound on frame positions, not on wall-clock timing.
TEST_P(HumanMelodyUnderJalv, PlaysTheOfflineEnginesChords) {
    ASSERT_FALSE(human.messages.empty());
    player.client().connect(player.port_name(), port(symbols::melody_in));
    chords.client().connect(port(symbols::chords_out), chords.port_name());
    ASSERT_TRUE(eventually([&] {
        return player.client().connected(player.port_name(), port(symbols::melody_in)) &&
               chords.client().connected(port(symbols::chords_out), chords.port_name());
    }));
    ASSERT_EQ(output(symbols::lstm_loaded), 1.0f) << "the bundle's model did not load:\n"
                                                  << jalv.output();

    const auto length = std::chrono::seconds(
        10 + static_cast<long>(human.messages.back().frame / static_cast<std::int64_t>(48000)));
    const duet::test::CleanTakeBudget budget;
    bool clean = false;
    std::int64_t start = 0;
    std::vector<jack::MidiEvent> chord_events;
    int played = 0; // takes the plugin heard (it remembers the bars of each)
    for (; !clean && budget.another(played); ++played) {
        ASSERT_TRUE(eventually([&] { return output(symbols::bar) == 0.0f; }, 30s)) << jalv.output();
        chords.drain();
        const std::size_t xruns = player.client().xruns();
        const std::size_t late = player.late_events();
        const std::uint32_t playbacks = player.playbacks();
        player.start_next_period();
        ASSERT_TRUE(eventually(
            [&] { return player.playbacks() == playbacks + 1 && player.finished(); }, length));
        start = static_cast<std::int64_t>(*player.start_frame()) + lead_in;
        ASSERT_TRUE(eventually([&] { return output(symbols::bar) == 0.0f; }, 30s)) << jalv.output();
        chord_events = chords.drain();
        clean = player.client().xruns() == xruns && player.late_events() == late;
    }
    ASSERT_TRUE(clean) << "every one of " << played << " takes overlapped an xrun";
    EXPECT_EQ(chords.overflowed(), 0u);
    std::vector<Event> recorded;
    for (const jack::MidiEvent& m : chord_events)
        recorded.push_back({static_cast<std::int64_t>(m.frame) - start, m.bytes});

    // (1) The offline engine, the melody's first note-on lead_in frames after its start, as many
    // times as the plugin heard it (listening remembers the bars played before: a take played
    // again is accompanied knowing the tune), each take after the last one's phrase ended.
    model::LstmChordModel lstm =
        model::LstmChordModel::load(resource("models") / accompanist::model_file);
    accompany::Engine engine(take::sample_rate, human_settings(human.bpm), &lstm);
    std::vector<Event> expected;
    std::vector<accompany::BarReport> reports; // the last take's, on its own frames
    for (int take_number = 0; take_number < played; ++take_number) {
        const std::int64_t origin = engine.now() + lead_in;
        std::vector<accompany::TimedMessage> input;
        for (const Event& e : human.messages)
            input.push_back({e.frame + origin, {0, 3, e.bytes}});
        const accompany::OfflineRun run = accompany::run_offline(engine, input, period);
        expected.clear();
        for (const accompany::TimedMessage& m : run.chords)
            expected.push_back({m.frame - origin, m.message.bytes});
        reports = run.reports;
        for (accompany::BarReport& r : reports)
            r.decided -= origin - lead_in;
    }
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(recorded, expected);

    // (2) Every note-on is released before its key sounds again, and at the end.
    std::map<int, int> sounding;
    for (const Event& e : recorded) {
        const bool off = (e.bytes[0] & 0xF0) == 0x80 || ((e.bytes[0] & 0xF0) == 0x90 && !e.on());
        int& count = sounding[(e.bytes[0] & 0x0F) * 128 + e.bytes[1]];
        count += e.on() ? 1 : off ? -1 : 0;
        EXPECT_TRUE(count == 0 || count == 1) << e;
    }
    for (const auto& [key, count] : sounding)
        EXPECT_EQ(count, 0) << "key " << key;

    // (3) Each played bar's first stroke (the first chord note-on at or after its decision)
    // against the human's nearest onset within 0.4 of the tracked beat.
    std::vector<std::int64_t> onsets;
    for (const Event& e : human.messages)
        if (e.on())
            onsets.push_back(e.frame);
    double sum = 0.0, worst = 0.0;
    int bars = 0;
    for (const accompany::BarReport& r : reports) {
        if (!r.played)
            continue;
        const auto stroke = std::find_if(recorded.begin(), recorded.end(), [&](const Event& e) {
            return e.on() && e.frame >= r.decided - lead_in;
        });
        if (stroke == recorded.end())
            continue;
        const double window = 0.4 * 60.0 / r.bpm * take::sample_rate;
        std::optional<std::int64_t> nearest;
        for (std::int64_t onset : onsets)
            if (std::abs(onset - stroke->frame) <= window &&
                (!nearest || std::abs(onset - stroke->frame) < std::abs(*nearest - stroke->frame)))
                nearest = onset;
        if (!nearest)
            continue;
        const double gap = 1000.0 * std::abs(*nearest - stroke->frame) / take::sample_rate;
        sum += gap;
        worst = std::max(worst, gap);
        ++bars;
    }
    ASSERT_GT(bars, 0);
    const double mean = sum / bars;
    std::printf("%s (%g BPM): %d bars, first stroke to nearest onset: mean %.1f ms, max %.1f ms\n",
                GetParam(), human.bpm, bars, mean, worst);
    RecordProperty("bars", bars);
    RecordProperty("mean_gap_ms", decimal(mean));
    RecordProperty("max_gap_ms", decimal(worst));
    EXPECT_LT(mean, 60.0);
    EXPECT_LT(worst, 200.0);

    EXPECT_EQ(jalv.stop(), "exited with status 0");
}

INSTANTIATE_TEST_SUITE_P(BundledMelodies, HumanMelodyUnderJalv,
                         ::testing::Values("frere_jacques", "jingle_bells", "ode_to_joy",
                                           "twinkle_twinkle"));

} // namespace
} // namespace duet::test
