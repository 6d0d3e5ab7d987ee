// The Duet Meter in the product's LV2 host (host::Instance, through Lv2TestHost): lilv loads the
// bundle from the build tree's lv2/ folder (LV2_PATH), and the test feeds atom-sequence MIDI with
// known onset frames, runs the plugin in 256-frame periods, and checks its control outputs, its
// notify objects, and that run() never allocates.
#include "allocation/allocation_counter.hpp"
#include "lv2_test_host.hpp"
#include "meter_messages.hpp"
#include "meter_uris.hpp"
#include "plain_instance.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <lv2/core/lv2.h>
#include <lv2/midi/midi.h>
#include <lv2/urid/urid.h>

namespace duet::test {
namespace {

namespace meter = plugins::meter;
namespace symbols = plugins::meter::symbols;
namespace valid_bits = plugins::meter::valid_bits;
using Kind = MeterMessage::Kind;

constexpr double rate = 48000.0;
// 90 BPM in 4/4 at 48 kHz: a beat is 60/90 s = 32000 frames, a bar 4 beats = 128000 frames
// = 8/3 s.
constexpr std::uint64_t beat = 32000;
constexpr std::uint64_t bar = 4 * beat;
constexpr double bar_seconds = 8.0 / 3.0;
// The human's first keystroke, 4800 frames = 0.1 s after activation: the line of bar 1.
constexpr std::uint64_t first = 4800;
constexpr double first_seconds = 0.1;
constexpr int bars = 8;
// Long enough for every bar's window (line + 0.25 s) to close after the last note.
constexpr std::uint64_t take_length = first + bars * bar + 48000;

constexpr std::uint8_t melody_key = 72;                          // C5, right hand
constexpr std::array<std::uint8_t, 3> chord_keys = {48, 52, 55}; // C3 E3 G3, left hand

constexpr double float_tolerance = 1e-6; // the outputs are floats
constexpr double tolerance = 1e-9;       // the notify objects carry doubles

// The human: quarter notes from frame `from`, one per `beat_frames`, for `count` beats; each
// note ends half a beat later with a note-on of velocity 0 (which is no onset).
void play_melody(Lv2TestHost& host, const std::string& port, std::uint64_t from,
                 std::uint64_t beat_frames, int count) {
    for (int i = 0; i < count; ++i) {
        const std::uint64_t on = from + static_cast<std::uint64_t>(i) * beat_frames;
        host.queue_midi(port, on, std::array<std::uint8_t, 3>{0x90, melody_key, 90});
        host.queue_midi(port, on + beat_frames / 2,
                        std::array<std::uint8_t, 3>{0x90, melody_key, 0});
    }
}

// The partner: a three-note chord from frame `from`, one per `bar_frames`, for `count` bars, on
// MIDI channel 2; each ends with note-offs half a bar later.
void play_chords(Lv2TestHost& host, const std::string& port, std::uint64_t from,
                 std::uint64_t bar_frames, int count) {
    for (int i = 0; i < count; ++i) {
        const std::uint64_t on = from + static_cast<std::uint64_t>(i) * bar_frames;
        for (std::uint8_t key : chord_keys) {
            host.queue_midi(port, on, std::array<std::uint8_t, 3>{0x91, key, 70});
            host.queue_midi(port, on + bar_frames / 2, std::array<std::uint8_t, 3>{0x81, key, 0});
        }
    }
}

Lv2TestHost::Options meter_options() {
    Lv2TestHost::Options options;
    options.sample_rate = rate;
    return options;
}

std::vector<MeterMessage> bars_only(const std::vector<MeterMessage>& messages) {
    std::vector<MeterMessage> result;
    for (const MeterMessage& message : messages)
        if (message.kind == Kind::bar)
            result.push_back(message);
    return result;
}

// Owns a lilv node.
using Node = std::unique_ptr<LilvNode, decltype(&lilv_node_free)>;

TEST(MeterBundle, LoadsFromLv2PathAsDuetMeterWithItsPorts) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    const LilvPlugin* plugin = host.plugin();
    LilvWorld* world = host.world();
    const Node name(lilv_plugin_get_name(plugin), lilv_node_free);
    EXPECT_STREQ(lilv_node_as_string(name.get()), "Duet Meter");

    const std::vector<std::string> expected = {
        symbols::human_in, symbols::partner_in,    symbols::piano_in,
        symbols::notify,   symbols::mode,          symbols::split_key,
        symbols::tempo,    symbols::beats_per_bar, symbols::tolerance,
        symbols::reset,    symbols::last_tg,       symbols::mean_abs_tg,
        symbols::si,       symbols::mae,           symbols::sae,
        symbols::entropy,  symbols::bars_measured, symbols::valid,
        symbols::grid};
    ASSERT_EQ(lilv_plugin_get_num_ports(plugin), expected.size());
    for (std::uint32_t i = 0; i < expected.size(); ++i) {
        const LilvPort* port = lilv_plugin_get_port_by_index(plugin, i);
        EXPECT_EQ(lilv_node_as_string(lilv_port_get_symbol(plugin, port)), expected[i]);
    }

    const Node midi_event(lilv_new_uri(world, LV2_MIDI__MidiEvent), lilv_node_free);
    for (const char* input : {symbols::human_in, symbols::partner_in, symbols::piano_in}) {
        const Node symbol(lilv_new_string(world, input), lilv_node_free);
        const LilvPort* port = lilv_plugin_get_port_by_symbol(plugin, symbol.get());
        ASSERT_NE(port, nullptr) << input;
        EXPECT_TRUE(lilv_port_supports_event(plugin, port, midi_event.get())) << input;
    }
    const Node hard_rt(lilv_new_uri(world, LV2_CORE__hardRTCapable), lilv_node_free);
    EXPECT_TRUE(lilv_plugin_has_feature(plugin, hard_rt.get()));
    const std::unique_ptr<LilvNodes, decltype(&lilv_nodes_free)> required(
        lilv_plugin_get_required_features(plugin), lilv_nodes_free);
    ASSERT_EQ(lilv_nodes_size(required.get()), 1u);
    EXPECT_STREQ(
        lilv_node_as_string(lilv_nodes_get(required.get(), lilv_nodes_begin(required.get()))),
        LV2_URID__map);
}

// The product's host offers every feature it has: plain lilv shows what the meter does without
// them. It needs urid:map; work:schedule is optional.
TEST(MeterBundle, DoesNotInstantiateWithoutUridMap) {
    EXPECT_TRUE(PlainInstance(meter::uris::plugin, rate, {.urid_map = false}).refused());
    EXPECT_FALSE(PlainInstance(meter::uris::plugin, rate, {.urid_map = true}).refused());
}

TEST(MeterBundle, TheAllocationCounterSeesThePluginAllocate) {
    // The zero counts below mean something only if allocations inside the plugin's module reach
    // the counting operator new: a new tempo makes activate() build a new Analyzer (plain lilv:
    // the product's host sets a control only in a period it runs, where the worker would build
    // the Analyzer instead).
    PlainInstance meter(meter::uris::plugin, rate, {});
    ASSERT_FALSE(meter.refused());
    float tempo = 90.0f;
    meter.connect(symbols::tempo, &tempo);
    meter.activate();
    tempo = 120.0f;
    meter.deactivate();
    CountAllocations window;
    meter.activate();
    EXPECT_GT(window.count(), 0u);
}

// Two inputs: the human plays quarter notes at 90 BPM, the partner a chord on every downbeat,
// always 960 frames = 20 ms after the human's note.
//   Heavy beats: human L_b = 0.1 + (b − 1)·8/3 s, partner L_b + 0.020 s.
//   TG = t_human − t_partner = −0.020 s in every bar (negative: the human struck first), so
//   mean |TG| = 0.020 s. Each chord is matched to the human note 20 ms before it (the next human
//   note is 0.647 s away, beyond the 0.25 s window): 8 deviations of −0.020 s, MAE 0.020 s,
//   SAE 8 × 0.020 = 0.160 s. Both phases advance 2π per 8/3 s with a constant offset: SI = 1.
//   Bars reached: the last note, 7 bars + 3 beats after L_1, lies in bar 8; bar 8's window
//   closes at L_8 + 0.25 s, before the take ends, so all 8 bars are measured.
//   Phase difference at the human's heavy beat of bar b >= 2: the partner's phase runs from its
//   beat b − 1 (at L_b − 8/3 + 0.02) to its beat b (L_b + 0.02), so at L_b it is
//   2π(b − 2 + (8/3 − 0.02)/(8/3)) and φH − φR = 2π·0.02/(8/3) = 0.015π rad. Bar 1 has none (no
//   partner beat before the human's first), and no phase samples when it closes.
TEST(MeterInLilv, TwoInputsPartnerTwentyMillisecondsLate) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    play_melody(host, symbols::human_in, first, beat, 4 * bars);
    play_chords(host, symbols::partner_in, first + 960, bar, bars);
    host.run(take_length);

    EXPECT_NEAR(host.control(symbols::last_tg), -0.020, float_tolerance);
    EXPECT_NEAR(host.control(symbols::mean_abs_tg), 0.020, float_tolerance);
    EXPECT_NEAR(host.control(symbols::si), 1.0, float_tolerance);
    EXPECT_NEAR(host.control(symbols::mae), 0.020, float_tolerance);
    EXPECT_NEAR(host.control(symbols::sae), 0.160, float_tolerance);
    EXPECT_EQ(host.control(symbols::bars_measured), 8.0f);
    const unsigned valid = valid_bits::last_tg | valid_bits::mean_abs_tg | valid_bits::si |
                           valid_bits::mae | valid_bits::sae | valid_bits::entropy;
    EXPECT_EQ(host.control(symbols::valid), static_cast<float>(valid));

    const std::vector<MeterMessage> messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 1u + bars); // the take's reset, then each bar once
    EXPECT_EQ(messages[0].kind, Kind::reset);
    EXPECT_LT(messages[0].frame, 256u) << "the reset comes in the first period";
    for (int b = 1; b <= bars; ++b) {
        SCOPED_TRACE("bar " + std::to_string(b));
        const MeterMessage& m = messages[static_cast<std::size_t>(b)];
        const double line = first_seconds + (b - 1) * bar_seconds;
        ASSERT_EQ(m.kind, Kind::bar);
        EXPECT_EQ(m.number, b);
        // Sent in the period where the window (line + 0.25 s) closes.
        const double closes = (line + 0.25) * rate;
        EXPECT_GE(static_cast<double>(m.frame), closes - 256.0);
        EXPECT_LE(static_cast<double>(m.frame), closes + 256.0);
        EXPECT_NEAR(m.line.value_or(-1.0), line, tolerance);
        EXPECT_NEAR(m.human_beat.value_or(-1.0), line, tolerance);
        EXPECT_NEAR(m.partner_beat.value_or(-1.0), line + 0.020, tolerance);
        EXPECT_NEAR(m.time_gap.value_or(-1.0), -0.020, tolerance);
        if (b == 1) {
            EXPECT_FALSE(m.human_progression);
            EXPECT_FALSE(m.partner_progression);
            EXPECT_FALSE(m.phase_difference);
            EXPECT_FALSE(m.phase_locking);
        } else {
            EXPECT_NEAR(m.human_progression.value_or(-1.0), bar_seconds, tolerance);
            EXPECT_NEAR(m.partner_progression.value_or(-1.0), bar_seconds, tolerance);
            EXPECT_NEAR(m.phase_difference.value_or(-1.0), 0.015 * std::numbers::pi, tolerance);
            EXPECT_NEAR(m.phase_locking.value_or(-1.0), 1.0, tolerance);
        }
    }
    EXPECT_EQ(host.allocations(), 0u);
}

// The host's clock jumps 0.3 s in bar 4 (the audio driver skipped cycles: a stalled machine),
// between the melody's second and third beats; the notes stay on the host's clock. A host that
// says so with a time:Position (after one at the start) keeps the meter on that clock: every bar
// is measured, TG −0.020 s as before. Without it the meter's time lags 0.3 s from then on, more
// than the 0.25 s window: bars 5 to 8 lose both players' downbeats.
enum class Telling {
    instance, ///< the product's host: the Instance sees its clock jump and writes the position
    queued,   ///< positions written with LV2's forge, as jalv writes them (the Instance's clock
              ///< runs on unbroken, so that only they tell)
    nothing,  ///< no position after the one the Instance writes at the start (at frame 0, where
              ///< the meter starts counting anyway)
};

// The take from frame `origin` on the host's clock.
void play_with_a_skip(Lv2TestHost& host, Telling telling, std::uint64_t origin = 0) {
    if (telling == Telling::queued)
        host.queue_position(symbols::human_in, 0); // where the clock is at the start, as hosts do
    play_melody(host, symbols::human_in, origin + first, beat, 4 * bars);
    play_chords(host, symbols::partner_in, origin + first + 960, bar, bars);
    const std::uint64_t skip_at = origin + first + 3 * bar + 3 * beat / 2;
    const std::uint64_t skip = 14400;
    host.run(skip_at - host.clock());
    if (telling == Telling::instance)
        host.skip(skip);
    else
        host.skip_unannounced(skip);
    if (telling == Telling::queued)
        host.queue_position(symbols::human_in, host.clock());
    host.run(origin + take_length - host.clock());
}

void expect_every_bar_on_the_hosts_clock(Lv2TestHost& host) {
    EXPECT_EQ(host.control(symbols::bars_measured), 8.0f);
    EXPECT_NEAR(host.control(symbols::mean_abs_tg), 0.020, float_tolerance);
    const std::vector<MeterMessage> messages = bars_only(take_meter_messages(host));
    ASSERT_EQ(messages.size(), static_cast<std::size_t>(bars));
    for (const MeterMessage& m : messages) {
        SCOPED_TRACE("bar " + std::to_string(m.number));
        const double line = first_seconds + static_cast<double>(m.number - 1) * bar_seconds;
        EXPECT_NEAR(m.human_beat.value_or(-1.0), line, tolerance);
        EXPECT_NEAR(m.time_gap.value_or(-1.0), -0.020, tolerance);
    }
    EXPECT_EQ(host.allocations(), 0u);
}

TEST(MeterInLilv, FollowsTheHostsClockAcrossSkippedCycles) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    play_with_a_skip(host, Telling::queued);
    expect_every_bar_on_the_hosts_clock(host);
}

TEST(MeterInLilv, FollowsTheProductHostsClockAcrossSkippedCycles) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    play_with_a_skip(host, Telling::instance);
    expect_every_bar_on_the_hosts_clock(host);
}

// A new block length deactivates and activates the meter, which then forgets where the host's
// clock is: the Instance tells it again, so that it follows a later skip.
TEST(MeterInLilv, FollowsTheProductHostsClockAcrossSkippedCyclesAfterANewBlockLength) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    host.run(2560);
    host.set_block_length(512);
    play_with_a_skip(host, Telling::instance, host.clock());
    EXPECT_EQ(host.control(symbols::bars_measured), 8.0f);
    EXPECT_NEAR(host.control(symbols::mean_abs_tg), 0.020, float_tolerance);
    EXPECT_EQ(host.allocations(), 0u);
}

TEST(MeterInLilv, WithoutTheHostsPositionASkipLosesTheBarsAfterIt) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    play_with_a_skip(host, Telling::nothing);
    EXPECT_EQ(host.control(symbols::bars_measured), 4.0f);
}

// One keyboard split at middle C: the melody (key 72) is the human, the chord (48, 52, 55) the
// partner, which now strikes 720 frames = 15 ms before each downbeat (its first chord comes
// before the human's first note, and still is bar 1's heavy beat).
//   TG = +0.015 s (positive: the partner struck first); MAE 0.015 s, SAE 0.120 s; all deviations
//   +0.015 s fall in one 10 ms bin, [0.01, 0.02): entropy 0 bits.
//   Phase difference at the human's beat of bar b: the partner's phase runs from its beat b
//   (L_b − 0.015) to its beat b + 1, so it is 2π(b − 1 + 0.015/(8/3)) there and φH − φR =
//   −2π·0.015/(8/3) = −0.01125π rad. It is known only once the partner's beat b + 1 has come,
//   after bar b's window closed: bar b is sent when it closes without it, and again with it,
//   for b = 1..7. Bar 8 has no partner beat 9: it is sent once.
TEST(MeterInLilv, SplitKeyboardPartnerFifteenMillisecondsEarly) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    host.control(symbols::mode) = meter::modes::split;
    host.control(symbols::split_key) = 60.0f;
    play_melody(host, symbols::piano_in, first, beat, 4 * bars);
    play_chords(host, symbols::piano_in, first - 720, bar, bars);
    // Anything on the two-input ports is ignored in split mode.
    play_melody(host, symbols::human_in, first + 100, beat, 4);
    host.run(take_length);

    EXPECT_NEAR(host.control(symbols::last_tg), 0.015, float_tolerance);
    EXPECT_NEAR(host.control(symbols::mean_abs_tg), 0.015, float_tolerance);
    EXPECT_NEAR(host.control(symbols::si), 1.0, float_tolerance);
    EXPECT_NEAR(host.control(symbols::mae), 0.015, float_tolerance);
    EXPECT_NEAR(host.control(symbols::sae), 0.120, float_tolerance);
    EXPECT_EQ(host.control(symbols::entropy), 0.0f);
    EXPECT_EQ(host.control(symbols::bars_measured), 8.0f);
    EXPECT_EQ(host.control(symbols::valid), 63.0f);

    const std::vector<MeterMessage> messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 1u + 2 * 7 + 1);
    EXPECT_EQ(messages[0].kind, Kind::reset);
    const std::vector<MeterMessage> sent = bars_only(messages);
    for (std::size_t i = 0; i < sent.size(); ++i) {
        const std::int64_t b = static_cast<std::int64_t>(i / 2) + 1;
        const bool second = i % 2 == 1;
        SCOPED_TRACE("message " + std::to_string(i) + ", bar " + std::to_string(b));
        EXPECT_EQ(sent[i].number, b);
        EXPECT_NEAR(sent[i].time_gap.value_or(-1.0), 0.015, tolerance);
        EXPECT_EQ(sent[i].phase_difference.has_value(), second);
    }
    const std::vector<MeterMessage> latest = latest_per_bar(messages);
    ASSERT_EQ(latest.size(), 8u);
    for (std::size_t i = 0; i < 7; ++i)
        EXPECT_NEAR(latest[i].phase_difference.value_or(0.0), -0.01125 * std::numbers::pi,
                    tolerance)
            << "bar " << i + 1;
    EXPECT_FALSE(latest[7].phase_difference);
    EXPECT_NEAR(latest[0].line.value_or(-1.0), first_seconds, tolerance);
    EXPECT_NEAR(latest[0].partner_beat.value_or(-1.0), first_seconds - 0.015, tolerance);
    EXPECT_EQ(host.allocations(), 0u);
}

// jalv 1.6.6 passes atom sequences that are only 4-byte aligned. The meter reads them byte-wise
// (UBSan, in the test build, rejects any misaligned member access) and measures as above.
TEST(MeterInLilv, ReadsSequencesThatAreOnlyFourByteAligned) {
    Lv2TestHost::Options options = meter_options();
    options.input_offset = 4;
    Lv2TestHost host(meter::uris::plugin, options);
    play_melody(host, symbols::human_in, first, beat, 4 * bars);
    play_chords(host, symbols::partner_in, first + 960, bar, bars);
    host.run(take_length);
    EXPECT_EQ(host.control(symbols::bars_measured), 8.0f);
    EXPECT_NEAR(host.control(symbols::last_tg), -0.020, float_tolerance);
    EXPECT_NEAR(host.control(symbols::mae), 0.020, float_tolerance);
    EXPECT_EQ(host.allocations(), 0u);
}

// After a take of 8 bars (as above, partner 20 ms late), a rising reset starts a new take: the
// outputs drop to 0 with no valid bits, notify says meter:Reset, and a second take of 3 bars is
// measured on its own, anchored at its first note (bar 1's line = that note's time).
TEST(MeterInLilv, ResetTriggerStartsANewTake) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    play_melody(host, symbols::human_in, first, beat, 4 * bars);
    play_chords(host, symbols::partner_in, first + 960, bar, bars);
    host.run(take_length);
    ASSERT_EQ(host.control(symbols::bars_measured), 8.0f);
    take_meter_messages(host);

    host.control(symbols::reset) = 1.0f;
    host.run(256);
    host.control(symbols::reset) = 0.0f;
    host.run(256);
    for (const char* output :
         {symbols::last_tg, symbols::mean_abs_tg, symbols::si, symbols::mae, symbols::sae,
          symbols::entropy, symbols::bars_measured, symbols::valid})
        EXPECT_EQ(host.control(output), 0.0f) << output;
    std::vector<MeterMessage> messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].kind, Kind::reset);

    // The second take: 3 bars (12 beats), first note 1 s from now.
    const std::uint64_t second = host.clock() + 48000;
    play_melody(host, symbols::human_in, second, beat, 12);
    play_chords(host, symbols::partner_in, second + 960, bar, 3);
    host.run(3 * bar + 96000);
    EXPECT_EQ(host.control(symbols::bars_measured), 3.0f);
    EXPECT_NEAR(host.control(symbols::last_tg), -0.020, float_tolerance);
    messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 3u);
    EXPECT_NEAR(messages[0].line.value_or(-1.0), static_cast<double>(second) / rate, tolerance);
    EXPECT_EQ(host.allocations(), 0u);
}

// A new tempo while running: run() asks the worker for an Analyzer on the new grid and swaps it
// in from work_response, which starts a new take. At 120 BPM a 4/4 bar lasts 2 s (96000
// frames): the human plays 3 bars of quarter notes (24000 frames apart), the partner 20 ms late,
// and the bar lines of the new take are 2 s apart.
TEST(MeterInLilv, ANewTempoRebuildsTheAnalyzerThroughTheWorker) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    host.run(2560);
    take_meter_messages(host);
    ASSERT_EQ(host.work_done(), 0u);

    host.control(symbols::tempo) = 120.0f;
    host.run(256); // requests the rebuild, which the worker's thread builds
    ASSERT_TRUE(host.wait_for_work(1));
    EXPECT_EQ(host.work_done(), 1u);
    // The response swaps it in after the next period's run; the period after announces the take.
    host.run(2 * 256);
    std::vector<MeterMessage> messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].kind, Kind::reset);

    const std::uint64_t start = host.clock() + 4800;
    play_melody(host, symbols::human_in, start, 24000, 12);
    play_chords(host, symbols::partner_in, start + 960, 96000, 3);
    host.run(3 * 96000 + 48000);
    EXPECT_EQ(host.control(symbols::bars_measured), 3.0f);
    messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i)
        EXPECT_NEAR(messages[i].line.value_or(-1.0),
                    static_cast<double>(start) / rate + 2.0 * static_cast<double>(i), tolerance);
    // The settings did not change again: no further work.
    EXPECT_EQ(host.work_done(), 1u);
    EXPECT_EQ(host.allocations(), 0u);
}

// Without a worker to build the Analyzer the grid settings are read at activation only. The
// product's host always offers work:schedule; here its queue has no room for a request (as when
// it is full), which leaves the meter as a host without a worker does: it asks again every
// period, and no rebuild comes. The human plays at 120 BPM (notes every 0.5 s) against the 90 BPM
// default grid after the tempo control was set to 120 while active: bar 2's line stays 8/3 s
// after bar 1's (its heavy beat is the note at 2.5 s, within 0.25 s of it). After deactivate and
// activate (the host's, for a new block length), the same playing gives lines 2 s apart.
TEST(MeterInLilv, WithoutAWorkerNewSettingsApplyAtActivation) {
    Lv2TestHost::Options options = meter_options();
    options.worker_queue = 8; // less than any request
    Lv2TestHost host(meter::uris::plugin, options);
    host.control(symbols::tempo) = 120.0f;
    const auto play_and_take = [&host] {
        const std::uint64_t start = host.clock() + 4800;
        play_melody(host, symbols::human_in, start, 24000, 8);
        host.run(4 * 48000);
        std::vector<MeterMessage> bars = bars_only(take_meter_messages(host));
        return bars.size() >= 2 && bars[0].line && bars[1].line ? *bars[1].line - *bars[0].line
                                                                : -1.0;
    };
    EXPECT_NEAR(play_and_take(), bar_seconds, tolerance);
    EXPECT_GT(host.work_refused(), 0u);
    EXPECT_EQ(host.work_done(), 0u);
    host.set_block_length(512);
    EXPECT_NEAR(play_and_take(), 2.0, tolerance);
    EXPECT_EQ(host.allocations(), 0u);
}

// With no room on notify (a buffer smaller than an empty sequence) nothing is written, and
// nothing is lost: once there is room again, the reset and all 8 bars arrive whole, in order.
TEST(MeterInLilv, BarsThatFindNoRoomOnNotifyComeLater) {
    Lv2TestHost host(meter::uris::plugin, meter_options());
    host.set_output_capacity(symbols::notify, 8);
    play_melody(host, symbols::human_in, first, beat, 4 * bars);
    play_chords(host, symbols::partner_in, first + 960, bar, bars);
    host.run(take_length);
    EXPECT_TRUE(take_meter_messages(host).empty());

    host.set_output_capacity(symbols::notify, 4096);
    host.run(256);
    const std::vector<MeterMessage> messages = take_meter_messages(host);
    ASSERT_EQ(messages.size(), 1u + bars);
    EXPECT_EQ(messages[0].kind, Kind::reset);
    for (int b = 1; b <= bars; ++b) {
        EXPECT_EQ(messages[static_cast<std::size_t>(b)].number, b);
        EXPECT_NEAR(messages[static_cast<std::size_t>(b)].time_gap.value_or(-1.0), -0.020,
                    tolerance);
    }
    EXPECT_EQ(host.allocations(), 0u);
}

} // namespace
} // namespace duet::test
