// The accompanist hosted by the engine, played through JACK: Duet's MidiPlayer plays the melody
// of accompanist_take.hpp into "Duet Accompanist:melody_in", MidiRecorders record chords_out and
// cue_out. What the accompanist must answer is worked out in accompanist_take.hpp; here, as in
// accompanist_jalv_test.cpp, with the template model, tempo prior 120 and a 0.1 s cue lead,
// anticipated, so the chords sound on the bar lines after the first.
#include "accompanist_take.hpp"
#include "jack/midi_player.hpp"
#include "jack/midi_recorder.hpp"
#include "jack_fixture.hpp"
#include "support/eventually.hpp"

#include <chrono>
#include <vector>

namespace duet::host::test {
namespace {

namespace take = duet::test::accompanist_take;
using duet::test::eventually;
using take::Event;
using namespace std::chrono_literals;

constexpr std::int64_t lead = 4800; // 0.1 s

std::vector<jack::MidiEvent> melody() {
    std::vector<jack::MidiEvent> events;
    for (const Event& e : take::melody(0))
        events.push_back({static_cast<std::uint32_t>(e.frame), 3, e.bytes});
    return events;
}

std::vector<Event> relative(const std::vector<jack::MidiEvent>& recorded, jack_nframes_t start) {
    std::vector<Event> events;
    for (const jack::MidiEvent& m : recorded)
        events.push_back({static_cast<std::int64_t>(m.frame) - static_cast<std::int64_t>(start),
                          {m.bytes[0], m.bytes[1], m.bytes[2]}});
    return events;
}

class HostedAccompanist : public HostJackTest {
protected:
    JackInstance accompanist{world, accompanist_uri, options()};
    jack::MidiPlayer player{melody(), server.client_name("player"), server.name()};
    jack::MidiRecorder chords{4096, server.client_name("chords"), server.name()};
    jack::MidiRecorder cues{4096, server.client_name("cues"), server.name()};

    void SetUp() override {
        accompanist.set_control("model", 1.0f); // the template baseline
        accompanist.set_control("tempo", take::tempo_bpm);
        accompanist.set_control("lead", 0.1f);
        accompanist.set_control("anticipate", 1.0f);
        accompanist.set_control("listen", 0.0f); // the take's chords are the paper's rule
        const std::string melody_in = accompanist.jack_port_name("melody_in");
        const std::string chords_out = accompanist.jack_port_name("chords_out");
        const std::string cue_out = accompanist.jack_port_name("cue_out");
        player.client().connect(player.port_name(), melody_in);
        chords.client().connect(chords_out, chords.port_name());
        cues.client().connect(cue_out, cues.port_name());
        ASSERT_TRUE(eventually([&] {
            return player.client().connected(player.port_name(), melody_in) &&
                   chords.client().connected(chords_out, chords.port_name()) &&
                   cues.client().connected(cue_out, cues.port_name());
        }));
        ASSERT_TRUE(eventually([&] {
            return accompanist.pending_control_changes() == 0 &&
                   accompanist.control("tracked_tempo") == take::tempo_bpm;
        }));
    }

    struct Take {
        std::vector<Event> chords;
        std::vector<Event> cues;
    };

    // Plays the melody once, from a second after now, until the accompanist has ended the
    // phrase; a take that overlapped an xrun (JACK keeps time sample-accurately only without
    // them) is played again.
    Take play() {
        constexpr int attempts = 4;
        for (int attempt = 0; attempt < attempts; ++attempt) {
            EXPECT_TRUE(eventually([&] { return accompanist.control("bar") == 0.0f; }, 30s));
            chords.drain();
            cues.drain();
            const std::size_t xruns = player.client().xruns();
            const std::size_t late = player.late_events();
            const jack_nframes_t start = player.client().frame_time() + 48000;
            player.start_at(start);
            EXPECT_TRUE(eventually(
                [&] { return player.start_frame() == start && player.finished(); }, 30s));
            // The bar output counts the bars while the phrase runs.
            EXPECT_TRUE(eventually([&] { return accompanist.control("bar") == 0.0f; }, 30s));
            Take recorded{relative(chords.drain(), start), relative(cues.drain(), start)};
            if (player.client().xruns() == xruns && player.late_events() == late)
                return recorded;
        }
        ADD_FAILURE() << "every one of " << attempts << " takes overlapped an xrun";
        return {};
    }
};

TEST_F(HostedAccompanist, PlaysAChordAtEachBarLineAfterTheFirst) {
    const Take played = play();
    const std::vector<Event> expected = take::chords(0);
    ASSERT_EQ(expected.size(), 18u);
    EXPECT_EQ(played.chords, expected);
    EXPECT_EQ(played.cues, take::with_lead(take::shifted(expected, -lead), 100));
    EXPECT_EQ(chords.overflowed() + cues.overflowed(), 0u);
    EXPECT_EQ(accompanist.midi_dropped(), 0u);
    EXPECT_EQ(accompanist.non_midi_output_events(), 0u);
}

// The chord octave, changed from this thread between takes, moves every chord note an octave up.
TEST_F(HostedAccompanist, AControlChangeChangesTheNotesThatComeOut) {
    accompanist.set_control("octave", 4.0f);
    ASSERT_TRUE(eventually([&] { return accompanist.pending_control_changes() == 0; }));
    const Take played = play();
    EXPECT_EQ(played.chords, take::chords(0, 0, 12));
}

// Bypassed in the middle of a chord: the next period sends All Notes Off on every channel of each
// MIDI output, and then nothing while the melody goes on; back, it plays again.
TEST_F(HostedAccompanist, BypassSilencesItWithAllNotesOffAndReturning) {
    const jack_nframes_t start = player.client().frame_time() + 48000;
    player.start_at(start);
    // The first chord (bar 2) sounds.
    std::vector<jack::MidiEvent> before;
    ASSERT_TRUE(eventually(
        [&] {
            for (const jack::MidiEvent& e : chords.drain())
                before.push_back(e);
            return before.size() >= 3;
        },
        30s));
    cues.drain();
    accompanist.set_bypassed(true);
    EXPECT_TRUE(accompanist.bypassed());
    const std::uint64_t ran = accompanist.periods();
    // Wait past the next bar line (bar 3's chord would sound there) while bypassed.
    const jack_nframes_t later = player.client().frame_time() + 2 * 96000;
    ASSERT_TRUE(eventually(
        [&] { return static_cast<std::int32_t>(player.client().frame_time() - later) >= 0; }, 30s));
    EXPECT_EQ(accompanist.periods(), ran) << "a bypassed plugin does not run";
    for (jack::MidiRecorder* output : {&chords, &cues}) {
        const std::vector<jack::MidiEvent> silenced = output->drain();
        ASSERT_EQ(silenced.size(), 16u) << "All Notes Off on 16 channels, once";
        for (std::size_t ch = 0; ch < 16; ++ch) {
            EXPECT_EQ(silenced[ch].bytes[0], 0xB0 | ch);
            EXPECT_EQ(silenced[ch].bytes[1], 123);
            EXPECT_EQ(silenced[ch].frame, silenced[0].frame);
        }
    }
    accompanist.set_bypassed(false);
    EXPECT_TRUE(eventually([&] { return accompanist.periods() > ran; }));
}

} // namespace
} // namespace duet::host::test
