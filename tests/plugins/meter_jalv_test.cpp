// The Duet Meter as a musician would run it outside Duet: a private jackd (dummy backend, 48 kHz,
// 1024-frame periods), jalv hosting the meter from the build tree as JACK client "Duet Meter", and
// Duet's own MidiPlayer clients playing a human into Duet Meter:human_in and a partner into
// Duet Meter:partner_in. jalv's console reports the meter's output controls ("monitors").
#include "jack/midi_player.hpp"
#include "jalv_process.hpp"
#include "meter_uris.hpp"
#include "support/eventually.hpp"
#include "support/jack_server.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::test {
namespace {

// Unique to this test process: tests run side by side on their own servers, and JACK 2 names a
// client's socket after the client, not the server (tests/CMakeLists.txt).
const std::string meter_client = "Duet Meter " + std::to_string(::getpid());

namespace symbols = plugins::meter::symbols;
using namespace std::chrono_literals;

// 180 BPM in 4/4 at 48 kHz (the meter's tempo control is set to 180): a beat is 1/3 s = 16000
// frames, a bar 4/3 s = 64000 frames.
constexpr std::uint32_t beat = 16000;
constexpr std::uint32_t bar = 4 * beat;
constexpr int bars = 4;
constexpr std::uint32_t partner_delay = 960; // 20 ms

// The human: quarter notes on key 72 for `bars` bars, each held half a beat.
std::vector<jack::MidiEvent> melody() {
    std::vector<jack::MidiEvent> events;
    for (std::uint32_t i = 0; i < 4 * bars; ++i) {
        events.push_back({i * beat, 3, {0x90, 72, 90}});
        events.push_back({i * beat + beat / 2, 3, {0x80, 72, 0}});
    }
    return events;
}

// The partner: a C major chord on every downbeat, `partner_delay` frames late, held half a bar.
std::vector<jack::MidiEvent> chords() {
    std::vector<jack::MidiEvent> events;
    for (std::uint32_t b = 0; b < bars; ++b)
        for (std::uint8_t key : {48, 52, 55}) {
            events.push_back({b * bar + partner_delay, 3, {0x90, key, 70}});
            events.push_back({b * bar + partner_delay + bar / 2, 3, {0x80, key, 0}});
        }
    std::stable_sort(
        events.begin(), events.end(),
        [](const jack::MidiEvent& a, const jack::MidiEvent& b) { return a.frame < b.frame; });
    return events;
}

const std::vector<std::string> outputs = {
    symbols::last_tg, symbols::mean_abs_tg,   symbols::si,   symbols::mae, symbols::sae,
    symbols::entropy, symbols::bars_measured, symbols::valid};

JalvProcess::Options meter_options(const std::string& server) {
    JalvProcess::Options options;
    options.plugin_uri = plugins::meter::uris::plugin;
    options.client_name = meter_client;
    options.server = server;
    options.lv2_path = binary_dir() / "lv2";
    options.controls = {"tempo=180"};
    options.preload = DUET_JALV_PRELOAD;
    return options;
}

// Periods of 1024 frames: the machine that runs the tests is shared and loaded, and longer
// periods leave the three clients more room before the server reports an xrun.
JackServer::Options server_options() {
    JackServer::Options options;
    options.period = 1024;
    return options;
}

class MeterUnderJalv : public ::testing::Test {
protected:
    JackServer server{server_options()};
    JalvProcess jalv{meter_options(server.name())};
    jack::MidiPlayer human{melody(), "human", server.name()};
    jack::MidiPlayer partner{chords(), "partner", server.name()};

    float output(const std::string& symbol) { return jalv.monitors(outputs).at(symbol); }
};

// The take, worked by hand as in meter_lilv_test.cpp: TG = t_human − t_partner = −0.020 s in each
// of the 4 bars, mean |TG| 0.020 s, every chord matched to the human note 20 ms before it (MAE
// 0.020 s, SAE 4 × 0.020 = 0.080 s), SI 1. The bars close: the last note is 3 beats into bar 4,
// past its window (line + 0.25 s). With jalv's default grid (90 BPM, 8/3 s bars) only 2 bars
// would be measured, so 4 also shows that -c tempo=180 reached the plugin before activation.
TEST_F(MeterUnderJalv, MeasuresTwoPlayersFedThroughJack) {
    human.client().connect(human.port_name(), meter_client + ":human_in");
    partner.client().connect(partner.port_name(), meter_client + ":partner_in");
    ASSERT_TRUE(eventually([&] {
        return human.client().connected(human.port_name(), meter_client + ":human_in") &&
               partner.client().connected(partner.port_name(), meter_client + ":partner_in");
    }));

    // JACK keeps time sample-accurately only in periods without xruns; a take that overlapped
    // one is played again after a reset (a shared, loaded machine has the odd xrun).
    constexpr int attempts = 6;
    bool clean = false;
    for (int attempt = 0; attempt < attempts && !clean; ++attempt) {
        if (attempt > 0) {
            jalv.command("set reset 1");
            ASSERT_TRUE(eventually([&] { return output(symbols::bars_measured) == 0.0f; }))
                << jalv.output();
            jalv.command("set reset 0");
        }
        const std::size_t xruns = human.client().xruns();
        const std::size_t late = human.late_events() + partner.late_events();
        const jack_nframes_t start = human.client().frame_time() + 48000;
        human.start_at(start);
        partner.start_at(start);
        // Until the players take up this start, finished() still describes the last playback.
        ASSERT_TRUE(eventually(
            [&] {
                return human.start_frame() == start && partner.start_frame() == start &&
                       human.finished() && partner.finished();
            },
            30s));
        // The last event (a note-off 0.83 s into bar 4) is past every decision: bar 4's window
        // (+0.25 s) and the last chord's match window (+0.27 s). jalv runs the plugin in the
        // same period, or the next.
        ASSERT_TRUE(eventually([&] { return output(symbols::bars_measured) >= bars; }))
            << jalv.output();
        clean =
            human.client().xruns() == xruns && human.late_events() + partner.late_events() == late;
    }
    ASSERT_TRUE(clean) << "every one of " << attempts << " takes overlapped an xrun";

    const auto values = jalv.monitors(outputs);
    SCOPED_TRACE("jalv's output:\n" + jalv.output());
    EXPECT_EQ(values.at(symbols::bars_measured), 4.0f);
    EXPECT_NEAR(values.at(symbols::last_tg), -0.020, 1e-6);
    EXPECT_NEAR(values.at(symbols::mean_abs_tg), 0.020, 1e-6);
    EXPECT_NEAR(values.at(symbols::si), 1.0, 1e-6);
    EXPECT_NEAR(values.at(symbols::mae), 0.020, 1e-6);
    EXPECT_NEAR(values.at(symbols::sae), 0.080, 1e-6);
    EXPECT_EQ(values.at(symbols::valid), 63.0f);

    // A new tempo reaches the plugin through jalv's worker thread: the rebuilt Analyzer starts a
    // new take, and the outputs drop to nothing measured.
    jalv.command("set tempo 120");
    EXPECT_TRUE(eventually([&] {
        const auto now = jalv.monitors(outputs);
        return now.at(symbols::bars_measured) == 0.0f && now.at(symbols::valid) == 0.0f;
    })) << jalv.output();

    EXPECT_EQ(jalv.stop(), "exited with status 0") << jalv.output();
}

} // namespace
} // namespace duet::test
