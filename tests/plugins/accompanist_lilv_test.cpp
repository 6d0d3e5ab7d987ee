// The Duet Accompanist in the product's LV2 host (host::Instance, through Lv2TestHost): lilv
// loads the bundle from the build tree's lv2/ folder (LV2_PATH), and the tests feed the melody of
// accompanist_take.hpp as atom-sequence MIDI in fixed periods, and check the chord and cue events
// the plugin writes (count, keys, frames), its output controls, that run() never allocates, its
// behaviour without its model file, on deactivation and with small output buffers, and its state
// through the host's save and restore (lilv's).
#include "accompanist_take.hpp"
#include "accompanist_uris.hpp"
#include "accompany/engine.hpp"
#include "allocation/allocation_counter.hpp"
#include "bar_report_reader.hpp"
#include "lv2_test_host.hpp"
#include "model/lstm_chord_model.hpp"
#include "music/chord.hpp"
#include "music/key.hpp"
#include "plain_instance.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <lv2/atom/atom.h>
#include <lv2/core/lv2.h>
#include <lv2/midi/midi.h>
#include <lv2/state/state.h>
#include <lv2/urid/urid.h>

namespace duet::test {
namespace {

namespace accompanist = plugins::accompanist;
namespace symbols = plugins::accompanist::symbols;
namespace take = accompanist_take;
using take::Event;

// The take's first note: 1 s and 100 frames after activation, inside a period of 64 or 256.
constexpr std::int64_t first = 48100;
// Past the take: the last chord is released at first + 4 bars - 960, the phrase ends 4 s (two
// bars of silence) after the last note-off.
constexpr std::uint64_t take_length = first + 12 * 48000;

using Node = std::unique_ptr<LilvNode, decltype(&lilv_node_free)>;
using Nodes = std::unique_ptr<LilvNodes, decltype(&lilv_nodes_free)>;

Lv2TestHost::Options host_options(std::uint32_t period = 256, std::uint32_t input_offset = 0) {
    Lv2TestHost::Options options;
    options.sample_rate = take::sample_rate;
    options.block_length = period;
    options.input_offset = input_offset;
    return options;
}

void queue(Lv2TestHost& host, const std::vector<Event>& events) {
    for (const Event& e : events)
        host.queue_midi(symbols::melody_in, static_cast<std::uint64_t>(e.frame), e.bytes);
}

// The MIDI events output port `symbol` wrote since the last call, on the host's clock.
std::vector<Event> take_midi(Lv2TestHost& host, const std::string& symbol) {
    const LV2_URID midi_event = host.map(LV2_MIDI__MidiEvent);
    std::vector<Event> events;
    for (const Lv2TestHost::OutputAtom& atom : host.take_output(symbol)) {
        EXPECT_EQ(atom.atom().type, midi_event) << symbol;
        EXPECT_EQ(atom.atom().size, 3u) << symbol;
        if (atom.atom().size != 3)
            continue;
        Event e;
        e.frame = static_cast<std::int64_t>(atom.frame);
        std::copy_n(atom.bytes.begin() + sizeof(LV2_Atom), 3, e.bytes.begin());
        events.push_back(e);
    }
    return events;
}

void use_template(Lv2TestHost& host) {
    host.control(symbols::model) = accompanist::models::template_baseline;
}

// The take's chords worked by hand are the paper's rule: the bar-line chord on every stroke.
void paper_rule(Lv2TestHost& host) {
    host.control(symbols::listen) = 0.0f;
}

std::string bundle_path(const Lv2TestHost& host) {
    char* path = lilv_node_get_path(lilv_plugin_get_bundle_uri(host.plugin()), nullptr);
    const std::string result = path != nullptr ? path : "";
    lilv_free(path);
    return result;
}

// ---- the bundle -----------------------------------------------------------------------------

TEST(AccompanistBundle, LoadsAsDuetAccompanistWithItsPorts) {
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    const LilvPlugin* plugin = host.plugin();
    LilvWorld* world = host.world();
    const Node name(lilv_plugin_get_name(plugin), lilv_node_free);
    EXPECT_STREQ(lilv_node_as_string(name.get()), "Duet Accompanist");

    const std::vector<std::string> expected = {symbols::melody_in,
                                               symbols::chords_out,
                                               symbols::cue_out,
                                               symbols::tempo,
                                               symbols::beats_per_bar,
                                               symbols::lead,
                                               symbols::anticipate,
                                               symbols::key,
                                               symbols::model,
                                               symbols::octave,
                                               symbols::velocity,
                                               symbols::channel,
                                               symbols::strokes,
                                               symbols::phrase_end_bars,
                                               symbols::tolerance,
                                               symbols::release_gap,
                                               symbols::bar,
                                               symbols::tracked_tempo,
                                               symbols::chord,
                                               symbols::next_chord,
                                               symbols::ck,
                                               symbols::lstm_loaded,
                                               symbols::reset,
                                               symbols::listen,
                                               symbols::downbeat_window,
                                               symbols::pickup,
                                               symbols::notify};
    ASSERT_EQ(lilv_plugin_get_num_ports(plugin), expected.size());
    for (std::uint32_t i = 0; i < expected.size(); ++i) {
        const LilvPort* port = lilv_plugin_get_port_by_index(plugin, i);
        EXPECT_EQ(lilv_node_as_string(lilv_port_get_symbol(plugin, port)), expected[i]);
    }

    const Node midi_event(lilv_new_uri(world, LV2_MIDI__MidiEvent), lilv_node_free);
    const Node input(lilv_new_uri(world, LV2_CORE__InputPort), lilv_node_free);
    for (const char* symbol : {symbols::melody_in, symbols::chords_out, symbols::cue_out}) {
        const Node s(lilv_new_string(world, symbol), lilv_node_free);
        const LilvPort* port = lilv_plugin_get_port_by_symbol(plugin, s.get());
        ASSERT_NE(port, nullptr) << symbol;
        EXPECT_TRUE(lilv_port_supports_event(plugin, port, midi_event.get())) << symbol;
        EXPECT_EQ(lilv_port_is_a(plugin, port, input.get()),
                  std::string(symbol) == symbols::melody_in)
            << symbol;
    }

    const Node hard_rt(lilv_new_uri(world, LV2_CORE__hardRTCapable), lilv_node_free);
    EXPECT_TRUE(lilv_plugin_has_feature(plugin, hard_rt.get()));
    const Nodes required(lilv_plugin_get_required_features(plugin), lilv_nodes_free);
    ASSERT_EQ(lilv_nodes_size(required.get()), 1u);
    EXPECT_STREQ(
        lilv_node_as_string(lilv_nodes_get(required.get(), lilv_nodes_begin(required.get()))),
        LV2_URID__map);
    const Node state_interface(lilv_new_uri(world, LV2_STATE__interface), lilv_node_free);
    EXPECT_TRUE(lilv_plugin_has_extension_data(plugin, state_interface.get()));

    const Node rdf_type(lilv_new_uri(world, "http://www.w3.org/1999/02/22-rdf-syntax-ns#type"),
                        lilv_node_free);
    const Node midi_plugin(lilv_new_uri(world, LV2_CORE_PREFIX "MIDIPlugin"), lilv_node_free);
    const Nodes types(lilv_plugin_get_value(plugin, rdf_type.get()), lilv_nodes_free);
    EXPECT_TRUE(lilv_nodes_contains(types.get(), midi_plugin.get()));

    // The model travels in the bundle.
    EXPECT_TRUE(std::filesystem::is_regular_file(std::filesystem::path(bundle_path(host)) /
                                                 accompanist::model_file));
}

// Every input control's default is accompany::Settings{}'s value, and its range is the one
// accompany::sanitized() keeps (the channel shown 1..16 for 0..15).
TEST(AccompanistBundle, ControlDefaultsAndRangesAreTheEngineSettings) {
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    const std::uint32_t count = lilv_plugin_get_num_ports(host.plugin());
    std::vector<float> minimum(count), maximum(count), initial(count);
    lilv_plugin_get_port_ranges_float(host.plugin(), minimum.data(), maximum.data(),
                                      initial.data());
    const auto index = [&](const char* symbol) {
        const Node s(lilv_new_string(host.world(), symbol), lilv_node_free);
        return lilv_port_get_index(host.plugin(),
                                   lilv_plugin_get_port_by_symbol(host.plugin(), s.get()));
    };
    struct Expected {
        const char* symbol;
        double minimum, maximum, initial;
    };
    const accompany::Settings d;
    const Expected expected[] = {
        {symbols::tempo, 30, 300, d.tempo_bpm},
        {symbols::beats_per_bar, 1, 12, double(d.beats_per_bar)},
        {symbols::lead, 0, 2, d.lead},
        {symbols::anticipate, 0, 1, d.decision == accompany::DecisionMode::anticipate ? 1.0 : 0.0},
        {symbols::key, -1, 23, double(accompany::key_code(d.key))},
        {symbols::model, 0, 1, d.model == accompany::ModelChoice::lstm ? 0.0 : 1.0},
        {symbols::octave, 1, 7, double(d.octave)},
        {symbols::velocity, 0, 127, double(d.velocity)},
        {symbols::channel, 1, 16, double(d.channel + 1)},
        {symbols::strokes, 0, 4, double(d.strokes)},
        {symbols::phrase_end_bars, 0.5, 16, d.phrase_end_bars},
        {symbols::tolerance, 0, 0.2, d.tolerance},
        {symbols::release_gap, 0, 0.2, d.release_gap},
        {symbols::listen, 0, 1, d.harmony == accompany::Harmony::listen ? 1.0 : 0.0},
        {symbols::downbeat_window, 0, 0.04, d.downbeat_window},
        {symbols::pickup, -1, 11.5, d.pickup_beats},
    };
    for (const Expected& e : expected) {
        SCOPED_TRACE(e.symbol);
        const std::uint32_t i = index(e.symbol);
        EXPECT_FLOAT_EQ(minimum[i], static_cast<float>(e.minimum));
        EXPECT_FLOAT_EQ(maximum[i], static_cast<float>(e.maximum));
        EXPECT_FLOAT_EQ(initial[i], static_cast<float>(e.initial));
    }
    // The ranges are sanitized()'s: values beyond them come back at the ends.
    accompany::Settings beyond;
    beyond.tempo_bpm = 1000;
    beyond.beats_per_bar = 13;
    beyond.lead = 3;
    beyond.octave = 8;
    beyond.velocity = 128;
    beyond.channel = 16;
    beyond.phrase_end_bars = 17;
    beyond.tolerance = 1;
    beyond.release_gap = 1;
    beyond.downbeat_window = 1;
    beyond.pickup_beats = 12;
    const accompany::Settings clamped = accompany::sanitized(beyond);
    EXPECT_EQ(clamped.tempo_bpm, 300.0);
    EXPECT_EQ(clamped.beats_per_bar, 12);
    EXPECT_EQ(clamped.lead, 2.0);
    EXPECT_EQ(clamped.octave, 7);
    EXPECT_EQ(clamped.velocity, 127);
    EXPECT_EQ(clamped.channel, 15);
    EXPECT_EQ(clamped.phrase_end_bars, 16.0);
    EXPECT_EQ(clamped.tolerance, 0.2);
    EXPECT_EQ(clamped.release_gap, 0.2);
    EXPECT_EQ(clamped.pickup_beats, 11.5); // half a beat short of a 12-beat bar
    EXPECT_EQ(clamped.downbeat_window, 0.04);
}

// The labels of the key control are music::Key's names, those of the chord outputs
// music::Chord's.
TEST(AccompanistBundle, EnumerationLabelsNameTheKeysAndChords) {
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    const auto labels = [&](const char* symbol) {
        const Node s(lilv_new_string(host.world(), symbol), lilv_node_free);
        const LilvPort* port = lilv_plugin_get_port_by_symbol(host.plugin(), s.get());
        LilvScalePoints* points = lilv_port_get_scale_points(host.plugin(), port);
        std::map<int, std::string> result;
        LILV_FOREACH(scale_points, i, points) {
            const LilvScalePoint* point = lilv_scale_points_get(points, i);
            result[lilv_node_as_int(lilv_scale_point_get_value(point))] =
                lilv_node_as_string(lilv_scale_point_get_label(point));
        }
        lilv_scale_points_free(points);
        return result;
    };
    std::map<int, std::string> keys = {{-1, "Auto"}};
    for (int code = 0; code < 24; ++code)
        keys[code] = accompany::key_from_code(code)->name();
    EXPECT_EQ(labels(symbols::key), keys);

    std::map<int, std::string> chords = {{-1, "None"}};
    for (music::Chord c : music::kAllChords)
        chords[music::index(c)] = std::string(music::name(c));
    EXPECT_EQ(labels(symbols::chord), chords);
    EXPECT_EQ(labels(symbols::next_chord), chords);

    EXPECT_EQ(labels(symbols::strokes),
              (std::map<int, std::string>{{0, "Paper rule"}, {1, "1"}, {2, "2"}, {4, "4"}}));
    EXPECT_EQ(labels(symbols::model),
              (std::map<int, std::string>{{0, "LSTM"}, {1, "Template baseline"}}));
}

// The product's host offers every feature it has: plain lilv shows the plugin refuse without
// urid:map.
TEST(AccompanistBundle, DoesNotInstantiateWithoutUridMap) {
    EXPECT_TRUE(
        PlainInstance(accompanist::uris::plugin, take::sample_rate, {.urid_map = false}).refused());
    EXPECT_FALSE(
        PlainInstance(accompanist::uris::plugin, take::sample_rate, {.urid_map = true}).refused());
}

TEST(AccompanistBundle, TheAllocationCounterSeesThePluginAllocate) {
    // The zero counts below mean something only if allocations inside the plugin's module reach
    // the counting operator new: instantiating it (the engine, the model) allocates, and here
    // nothing but the plugin runs inside the window.
    const PlainInstance plain(accompanist::uris::plugin, take::sample_rate, {});
    ASSERT_FALSE(plain.refused());
    const LV2_Descriptor* descriptor = lilv_instance_get_descriptor(plain.instance());
    const std::string bundle = plain.bundle_path() + "/";
    LV2_Handle instance = nullptr;
    std::size_t allocations = 0;
    {
        CountAllocations window;
        instance = descriptor->instantiate(descriptor, take::sample_rate, bundle.c_str(),
                                           plain.features());
        allocations = window.count();
    }
    ASSERT_NE(instance, nullptr);
    descriptor->cleanup(instance);
    EXPECT_GT(allocations, 0u);
}

// A copy of the bundle whose model file is not a model: the plugin says so through the host's
// log, reports lstm_loaded = 0, and plays the template baseline although the model control asks
// for the LSTM.
TEST(AccompanistBundle, WithoutAUsableModelItLogsWhyAndPlaysTheTemplate) {
    const std::filesystem::path source = binary_dir() / "lv2" / "accompanist.lv2";
    const std::filesystem::path lv2_dir = binary_dir() / "accompanist_test_scratch";
    const std::filesystem::path bundle = lv2_dir / "accompanist.lv2";
    std::filesystem::remove_all(lv2_dir);
    std::filesystem::create_directories(bundle);
    for (const char* file : {"manifest.ttl", "accompanist.ttl", "accompanist.so"})
        std::filesystem::copy_file(source / file, bundle / file);
    std::ofstream(bundle / accompanist::model_file) << "not a model\n";

    Lv2TestHost::Options options = host_options();
    options.lv2_path = lv2_dir.string();
    Lv2TestHost host(accompanist::uris::plugin, options);
    ASSERT_EQ(host.log_messages().size(), 1u);
    EXPECT_NE(host.log_messages()[0].find("cannot load the chord model"), std::string::npos)
        << host.log_messages()[0];
    EXPECT_NE(host.log_messages()[0].find(accompanist::model_file), std::string::npos)
        << host.log_messages()[0];

    host.control(symbols::tempo) = take::tempo_bpm;
    paper_rule(host);
    ASSERT_EQ(host.control(symbols::model), accompanist::models::lstm);
    queue(host, take::melody(first));
    host.run(take_length);
    EXPECT_EQ(host.control(symbols::lstm_loaded), 0.0f);
    EXPECT_EQ(take_midi(host, symbols::chords_out), take::chords(first));
    EXPECT_EQ(host.allocations(), 0u);
}

// ---- the take, period by period --------------------------------------------------------------

struct Periods {
    std::uint32_t period;
    std::uint32_t input_offset; ///< 4: melody_in aligned as jalv 1.6.6 aligns it
};

// Printed into the test names: "period64", "period256_offset4".
std::ostream& operator<<(std::ostream& out, const Periods& p) {
    out << "period" << p.period;
    if (p.input_offset != 0)
        out << "_offset" << p.input_offset;
    return out;
}

// What accompany::Engine, run directly, writes on chords_out for the take in periods of `period`.
std::vector<Event> engine_chords(accompany::Engine& engine, std::uint32_t period) {
    const std::vector<Event> input = take::melody(first);
    std::vector<Event> chords;
    std::size_t next = 0;
    for (std::int64_t start = 0; start < static_cast<std::int64_t>(take_length); start += period) {
        std::vector<midi::MidiEvent> events;
        for (; next < input.size() && input[next].frame < start + period; ++next)
            events.push_back(
                {static_cast<std::uint32_t>(input[next].frame - start), 3, input[next].bytes});
        engine.process(period, events);
        for (const midi::MidiEvent& m : engine.chords())
            chords.push_back({start + m.frame, m.bytes});
    }
    return chords;
}

class AccompanistInLilv : public ::testing::TestWithParam<Periods> {
protected:
    Lv2TestHost host{accompanist::uris::plugin,
                     host_options(GetParam().period, GetParam().input_offset)};

    void SetUp() override {
        host.control(symbols::tempo) = take::tempo_bpm;
        paper_rule(host);
    }
    void run_to(std::uint64_t frame) {
        if (frame > host.clock())
            host.run(frame - host.clock());
    }
};

INSTANTIATE_TEST_SUITE_P(Periods, AccompanistInLilv,
                         ::testing::Values(Periods{64, 0}, Periods{256, 0}, Periods{256, 4}));

// The template's chords of accompanist_take.hpp, each note at its exact frame, on both outputs
// (lead 0: the cue is the chord), and the output controls along the way.
TEST_P(AccompanistInLilv, TemplateChordsSoundOnTheBarLines) {
    use_template(host);
    queue(host, take::melody(first));

    run_to(first + take::bar + take::beat); // bar 2, after its stroke
    EXPECT_EQ(host.control(symbols::bar), 2.0f);
    EXPECT_EQ(host.control(symbols::chord), static_cast<float>(music::index(music::Chord::C)));
    EXPECT_EQ(host.control(symbols::ck), 1.0f);
    EXPECT_NEAR(host.control(symbols::tracked_tempo), 120.0, 1e-3);
    EXPECT_EQ(host.control(symbols::lstm_loaded), 1.0f);
    run_to(first + 3 * take::bar + take::beat); // bar 4
    EXPECT_EQ(host.control(symbols::bar), 4.0f);
    EXPECT_EQ(host.control(symbols::chord), static_cast<float>(music::index(music::Chord::G)));
    run_to(take_length); // the phrase has ended
    EXPECT_EQ(host.control(symbols::bar), 0.0f);
    EXPECT_EQ(host.control(symbols::chord), accompanist::chords::none);
    EXPECT_EQ(host.control(symbols::ck), 0.0f);

    const std::vector<Event> chords = take_midi(host, symbols::chords_out);
    EXPECT_EQ(chords, take::chords(first));
    EXPECT_EQ(take_midi(host, symbols::cue_out), take::with_lead(chords, 0));
    EXPECT_EQ(host.allocations(), 0u);

    // Each decision went out on notify: bars 2 to 4 with their chords, one stroke, the bar line
    // where the take puts it; bar 5 rests (bar 4 was silent).
    const accompanist::BarReportReader reader([this](const char* uri) { return host.map(uri); });
    std::vector<accompanist::BarDecision> decisions;
    for (const Lv2TestHost::OutputAtom& out : host.take_output(symbols::notify)) {
        std::string problem;
        const auto d = reader.read(static_cast<std::int64_t>(out.frame), out.atom().type,
                                   out.bytes.data() + sizeof(LV2_Atom), out.atom().size, problem);
        ASSERT_TRUE(d) << problem;
        decisions.push_back(*d);
    }
    ASSERT_EQ(decisions.size(), 4u);
    const music::Chord expected[] = {music::Chord::C, music::Chord::C, music::Chord::G};
    for (std::size_t b = 0; b < decisions.size(); ++b) {
        const accompanist::BarDecision& d = decisions[b];
        EXPECT_EQ(d.number, static_cast<std::int64_t>(b + 2));
        EXPECT_EQ(d.frame + d.line_offset, first + static_cast<std::int64_t>(b + 1) * take::bar)
            << "bar " << d.number;
        EXPECT_FALSE(d.used_lstm);
        EXPECT_NEAR(d.tempo, 120.0, 1e-3);
        if (b < 3) {
            EXPECT_TRUE(d.played);
            EXPECT_EQ(d.chord, music::index(expected[b]));
            EXPECT_EQ(d.strokes, 1);
        } else {
            EXPECT_FALSE(d.played);
            EXPECT_EQ(d.chord, -1);
        }
    }
}

// Anticipating with lead 0.1 s = 4800 frames: the chord is decided 0.1 s before each bar line,
// so the chords still sound on the lines, and every cue event (note-ons and note-offs) comes
// exactly 4800 frames before its chord event.
TEST_P(AccompanistInLilv, AnticipatingSendsEachCueLeadBeforeItsChord) {
    use_template(host);
    host.control(symbols::lead) = 0.1f;
    host.control(symbols::anticipate) = 1.0f;
    queue(host, take::melody(first));
    run_to(take_length);
    const std::vector<Event> chords = take_midi(host, symbols::chords_out);
    EXPECT_EQ(chords, take::chords(first));
    EXPECT_EQ(take_midi(host, symbols::cue_out),
              take::with_lead(take::shifted(chords, -4800), 100));
    EXPECT_EQ(host.allocations(), 0u);
}

// At the bar line (the paper) with lead 0.1 s: the cue goes out on the line and the chord 4800
// frames later; the releases stay planned from the next line (960 frames before it), and the
// cues keep the lead.
TEST_P(AccompanistInLilv, AtTheBarLineTheChordSoundsLeadAfterItsCue) {
    use_template(host);
    host.control(symbols::lead) = 0.1f;
    queue(host, take::melody(first));
    run_to(take_length);
    const std::vector<Event> chords = take_midi(host, symbols::chords_out);
    EXPECT_EQ(chords, take::chords(first, 4800));
    EXPECT_EQ(take_midi(host, symbols::cue_out),
              take::with_lead(take::shifted(chords, -4800), 100));
    EXPECT_EQ(host.allocations(), 0u);
}

// The bundled LSTM: the strokes fall on the same frames (timing and CK do not depend on the
// model), and every event equals what accompany::Engine, run directly with the same model file
// and settings in the same periods, writes.
TEST_P(AccompanistInLilv, LstmChordsAreTheEnginesChords) {
    queue(host, take::melody(first));
    run_to(take_length);
    EXPECT_EQ(host.control(symbols::lstm_loaded), 1.0f);
    const std::vector<Event> chords = take_midi(host, symbols::chords_out);

    model::LstmChordModel lstm =
        model::LstmChordModel::load(resource("models") / accompanist::model_file);
    accompany::Settings settings;
    settings.tempo_bpm = take::tempo_bpm;
    settings.harmony = accompany::Harmony::bar;
    accompany::Engine engine(take::sample_rate, settings, &lstm);
    const std::vector<Event> expected = engine_chords(engine, GetParam().period);
    EXPECT_EQ(chords, expected);

    std::vector<std::int64_t> strokes;
    for (const Event& e : chords)
        if (e.on() && (strokes.empty() || strokes.back() != e.frame))
            strokes.push_back(e.frame);
    EXPECT_EQ(strokes, (std::vector<std::int64_t>{first + take::bar, first + 2 * take::bar,
                                                  first + 3 * take::bar}));
    EXPECT_EQ(chords.size(), 18u);
    EXPECT_EQ(host.allocations(), 0u);
}

// Listening, the plugin's default: bar 3 (G B D G) is heard under bar 2's C, and a corrective
// stroke with a chord holding B follows within the bar; every event is the engine's with its
// default settings.
TEST_P(AccompanistInLilv, ListeningCorrectsAClashAsTheEngineDoes) {
    host.control(symbols::listen) = 1.0f;
    use_template(host);
    queue(host, take::melody(first));
    run_to(take_length);
    const std::vector<Event> chords = take_midi(host, symbols::chords_out);

    accompany::Settings settings;
    settings.tempo_bpm = take::tempo_bpm;
    settings.model = accompany::ModelChoice::template_baseline;
    accompany::Engine engine(take::sample_rate, settings, nullptr);
    const std::vector<Event> expected = engine_chords(engine, GetParam().period);
    EXPECT_EQ(chords, expected);
    bool corrected = false;
    for (const Event& e : chords)
        if (e.on() && e.frame > first + 2 * take::bar && e.frame < first + 3 * take::bar &&
            e.bytes[1] % 12 == 11)
            corrected = true;
    EXPECT_TRUE(corrected);
    EXPECT_GE(engine.corrections(), 1u);
    EXPECT_EQ(host.allocations(), 0u);
}

// Every control moved while the take plays, some to absurd values: the settings reach the engine
// through set_settings() in run(), which allocates nothing.
TEST_P(AccompanistInLilv, MovingEveryControlWhilePlayingAllocatesNothing) {
    queue(host, take::melody(first));
    run_to(first + take::bar / 2);
    for (const char* symbol :
         {symbols::tempo, symbols::beats_per_bar, symbols::lead, symbols::anticipate, symbols::key,
          symbols::model, symbols::octave, symbols::velocity, symbols::channel, symbols::strokes,
          symbols::phrase_end_bars, symbols::tolerance, symbols::release_gap, symbols::listen,
          symbols::downbeat_window}) {
        host.control(symbol) = 1e9f;
        run_to(host.clock() + 4 * GetParam().period);
        host.control(symbol) = -1e9f;
        run_to(host.clock() + 4 * GetParam().period);
        host.control(symbol) = 1.0f;
    }
    run_to(take_length);
    EXPECT_EQ(host.allocations(), 0u);
    // Whatever was played, every note-on got its note-off.
    for (const char* output : {symbols::chords_out, symbols::cue_out}) {
        std::map<int, int> sounding;
        for (const Event& e : take_midi(host, output))
            if ((e.bytes[0] & 0xF0) != 0xB0) // not the cues' lead
                sounding[(e.bytes[0] & 0x0F) * 128 + e.bytes[1]] += e.on() ? 1 : -1;
        for (const auto& [key, count] : sounding)
            EXPECT_EQ(count, 0) << output << " key " << key;
    }
}

// ---- deactivation, small buffers ------------------------------------------------------------

/// Runs `host` (in periods of 64) with the template model and plays the take into bar 2, whose
/// chord (three notes) then sounds; takes what both outputs wrote so far. Of the melody, only the
/// notes until bar 2's first are queued: the host's clock runs on, and later notes would start a
/// new phrase.
std::vector<Event> sound_bar_two(Lv2TestHost& host) {
    host.control(symbols::tempo) = take::tempo_bpm;
    paper_rule(host);
    use_template(host);
    std::vector<Event> melody = take::melody(first);
    std::erase_if(melody, [](const Event& e) { return e.frame >= first + take::bar + take::beat; });
    queue(host, melody);
    host.run(first + take::bar + 1000);
    take_midi(host, symbols::cue_out);
    return take_midi(host, symbols::chords_out);
}

// Deactivation ends the phrase: the first period after the plugin is activated again releases
// the chord that was sounding, at its first frame, on both outputs. The product's host
// deactivates and activates a plugin when the block length changes (JACK's buffer size).
TEST(AccompanistLifecycle, DeactivationReleasesTheSoundingChord) {
    Lv2TestHost host(accompanist::uris::plugin, host_options(64));
    ASSERT_EQ(sound_bar_two(host).size(), 3u);
    host.set_block_length(128); // deactivates, then activates
    const auto at = static_cast<std::int64_t>(host.clock());
    host.run(128);
    const std::vector<Event> released = {
        {at, {0x80, 48, 0}}, {at, {0x80, 52, 0}}, {at, {0x80, 55, 0}}};
    EXPECT_EQ(take_midi(host, symbols::chords_out), released);
    EXPECT_EQ(take_midi(host, symbols::cue_out), released);
    EXPECT_EQ(host.control(symbols::bar), 0.0f);
    host.run(4 * 48000);
    EXPECT_TRUE(take_midi(host, symbols::chords_out).empty());
    EXPECT_EQ(host.allocations(), 0u);
}

// A rise of the reset trigger ends the phrase as deactivation does: the period that sees it
// releases the sounding chord at its first frame and the bar output returns to 0; holding the
// trigger high does nothing more, and the next note starts a phrase at bar 1 again.
TEST(AccompanistLifecycle, ResetEndsThePhraseOnItsRise) {
    Lv2TestHost host(accompanist::uris::plugin, host_options(64));
    ASSERT_EQ(sound_bar_two(host).size(), 3u);
    ASSERT_EQ(host.control(symbols::bar), 2.0f);

    host.control(symbols::reset) = 1.0f;
    host.run(64);
    const std::vector<Event> released = {
        {0, {0x80, 48, 0}}, {0, {0x80, 52, 0}}, {0, {0x80, 55, 0}}};
    const std::vector<Event> chords = take_midi(host, symbols::chords_out);
    ASSERT_EQ(chords.size(), 3u);
    for (std::size_t i = 0; i < chords.size(); ++i)
        EXPECT_EQ(chords[i].bytes, released[i].bytes);
    EXPECT_EQ(host.control(symbols::bar), 0.0f);
    host.run(64 * 10); // still high: no second reset, nothing sounds
    EXPECT_TRUE(take_midi(host, symbols::chords_out).empty());
    host.control(symbols::reset) = 0.0f;
    host.run(64);
    EXPECT_EQ(host.allocations(), 0u);
}

// A host that gives chords_out room for two events per period: a stroke's third note (and the
// third of each release) waits for the next period and goes out at its first frame; nothing is
// lost and the sequence never outgrows the room. cue_out has the usual room and is on time.
TEST(AccompanistLifecycle, ASmallOutputBufferDelaysButLosesNothing) {
    constexpr std::uint32_t period = 256;
    constexpr std::uint32_t event_size = sizeof(LV2_Atom_Event) + 8;
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    host.control(symbols::tempo) = take::tempo_bpm;
    paper_rule(host);
    use_template(host);
    // The plugin takes the chunk's size for its room, which is the capacity less the chunk's
    // header.
    host.set_output_capacity(symbols::chords_out,
                             sizeof(LV2_Atom) + sizeof(LV2_Atom_Sequence) + 2 * event_size);
    queue(host, take::melody(first));
    std::vector<Event> chords;
    while (host.clock() < take_length) {
        host.run(period);
        const std::vector<Event> written = take_midi(host, symbols::chords_out);
        EXPECT_LE(written.size(), 2u) << "in the period from " << host.clock() - period;
        chords.insert(chords.end(), written.begin(), written.end());
    }
    std::vector<Event> expected = take::chords(first);
    for (std::size_t i = 2; i < expected.size(); i += 3)
        expected[i].frame = (expected[i].frame / period + 1) * period;
    EXPECT_EQ(chords, expected);
    EXPECT_EQ(take_midi(host, symbols::cue_out), take::with_lead(take::chords(first), 0));
    EXPECT_EQ(host.allocations(), 0u);
}

// ---- state ----------------------------------------------------------------------------------

// A session in G major with the template: what jalv would save.
std::string saved_session() {
    Lv2TestHost host(accompanist::uris::plugin, host_options(64));
    host.control(symbols::key) = 7.0f; // G
    use_template(host);
    host.run(64);
    return host.save_state();
}

TEST(AccompanistState, SavesItsVersionModelAndKeyBesideThePorts) {
    const std::string turtle = saved_session();
    SCOPED_TRACE(turtle);
    EXPECT_NE(turtle.find("accompanist#stateVersion"), std::string::npos);
    EXPECT_NE(turtle.find("accompanist#model"), std::string::npos);
    EXPECT_NE(turtle.find("\"template\""), std::string::npos);
    EXPECT_NE(turtle.find("accompanist#key"), std::string::npos);
    EXPECT_NE(turtle.find("\"G\""), std::string::npos);
    // lilv saves the ports' values too (the key control's symbol with its value 7).
    EXPECT_NE(turtle.find("\"key\""), std::string::npos);
}

// A host that restores only the plugin's properties (not the ports, which stay at their defaults,
// C major and the LSTM): the session's key and model still apply. The melody, a fifth up in G,
// goes into C as C E G C | C E G C | G B D G; the template gives C, C, G, voiced back in G
// (shift +5 into C, so 5 semitones down): G2 B2 D3 = 43 47 50 twice, then D3 F#3 A3 = 50 54 57.
// Saving again gives the same properties back.
TEST(AccompanistState, RestoredPropertiesApplyWhenTheHostKeepsNoPortValues) {
    const std::string session = saved_session();
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    host.control(symbols::tempo) = take::tempo_bpm;
    paper_rule(host);
    host.restore_state(session, false);
    EXPECT_EQ(host.control(symbols::key), 0.0f);
    EXPECT_EQ(host.control(symbols::model), accompanist::models::lstm);

    const std::string again = host.save_state();
    EXPECT_NE(again.find("\"template\""), std::string::npos) << again;
    EXPECT_NE(again.find("\"G\""), std::string::npos) << again;

    queue(host, take::melody(first, 7));
    host.run(take_length);
    EXPECT_EQ(take_midi(host, symbols::chords_out), take::chords(first, 0, -5));
    EXPECT_EQ(host.allocations(), 0u);
}

// A host that restores the ports as well (jalv, Carla): the controls come back.
TEST(AccompanistState, RestoringWithThePortsSetsTheControls) {
    const std::string session = saved_session();
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    host.restore_state(session, true);
    EXPECT_EQ(host.control(symbols::key), 7.0f);
    EXPECT_EQ(host.control(symbols::model), accompanist::models::template_baseline);
    host.control(symbols::tempo) = take::tempo_bpm;
    paper_rule(host);
    queue(host, take::melody(first, 7));
    host.run(take_length);
    EXPECT_EQ(take_midi(host, symbols::chords_out), take::chords(first, 0, -5));
}

// A restored key holds until its control moves; then the control decides again: set to F major
// (shift -5 into C), the melody a fourth up comes back as C, C, G voiced 5 semitones up.
TEST(AccompanistState, MovingARestoredControlHandsItBackToThePort) {
    const std::string session = saved_session();
    Lv2TestHost host(accompanist::uris::plugin, host_options());
    host.control(symbols::tempo) = take::tempo_bpm;
    paper_rule(host);
    host.restore_state(session, false);
    host.run(256);
    host.control(symbols::key) = 5.0f; // F
    queue(host, take::melody(first, 5));
    host.run(take_length - host.clock());
    EXPECT_EQ(take_midi(host, symbols::chords_out), take::chords(first, 0, 5));
    const std::string saved = host.save_state();
    EXPECT_NE(saved.find("\"F\""), std::string::npos) << saved;
    EXPECT_NE(saved.find("\"template\""), std::string::npos) << saved;
}

} // namespace
} // namespace duet::test
