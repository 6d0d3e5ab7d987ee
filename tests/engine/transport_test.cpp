// The transport over a real rehearsal: a live take follows whatever is patched into the
// accompanist (here a second player standing in for a keyboard, patched in after the recorder
// opened), the player stops on request, and the monitor keeps the last seconds of both voices.
#include "../plugins/clean_takes.hpp"
#include "engine/demo.hpp"
#include "engine/transport.hpp"
#include "engine_fixture.hpp"
#include "jack/midi_player.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <string>

#include <unistd.h>

namespace duet::engine::test {
namespace {

using duet::test::eventually;
using namespace std::chrono_literals;

class TransportTest : public EngineJackTest {
protected:
    ScratchDir scratch{"transport-test"};
    const std::filesystem::path& dir = scratch.path;
};

/// Frère Jacques' first bars as a keyboard would send them: quarter notes at 100 BPM.
std::vector<jack::MidiEvent> keyboard_melody(int notes) {
    std::vector<jack::MidiEvent> events;
    const std::uint8_t keys[] = {60, 62, 64, 60};
    for (int i = 0; i < notes; ++i) {
        const auto on = static_cast<std::uint32_t>(i * 28800); // 0.6 s at 48 kHz
        const std::uint8_t key = keys[i % 4];
        events.push_back({on, 3, {0x90, key, 90}});
        events.push_back({on + 24000, 3, {0x80, key, 0}});
    }
    return events;
}

TEST_F(TransportTest, ALiveTakeFollowsAKeyboardPatchedInLater) {
    // The notes' spacing holds to the millisecond only in a take without an xrun (a skipped
    // cycle moves a note by a period or more): a take that had one measures the machine's load,
    // and the rehearsal is opened and played again while the budget lasts.
    const duet::test::CleanTakeBudget budget;
    std::string why;
    for (int played = 0; budget.another(played); ++played) {
        Session session = new_session(suffix);
        session.keyboard.auto_connect = false;
        Rehearsal rehearsal(session, options());
        Transport transport(rehearsal);
        EXPECT_FALSE(transport.has_player());
        ASSERT_TRUE(transport.can_record());
        EXPECT_THROW(transport.play(), std::logic_error);
        transport.record();
        EXPECT_TRUE(transport.recording());

        // Sixteen notes (four bars of 4/4 at 100 BPM), then patched into the accompanist only.
        jack::MidiPlayer keyboard(keyboard_melody(16), "keyboard" + suffix, server.name());
        const std::string melody_in = rehearsal.accompanist()->jack_port_name("melody_in");
        observer.connect(keyboard.port_name(), melody_in);
        ASSERT_TRUE(
            eventually([&] { return observer.connected(keyboard.port_name(), melody_in); }));
        // The recorder follows the patch within a poll.
        ASSERT_TRUE(eventually([&] {
            transport.poll();
            return observer.connected(keyboard.port_name(),
                                      "Duet Take Melody" + suffix + ":midi_in");
        }));
        const std::size_t xruns = keyboard.client().xruns();
        keyboard.start_at(keyboard.client().frame_time() + 4800);
        ASSERT_TRUE(eventually(
            [&] {
                transport.poll();
                return keyboard.finished();
            },
            30s));
        // The chords of bars 2 to 4 sounded (three triads); give the last release a moment.
        ASSERT_TRUE(eventually(
            [&] {
                transport.poll();
                return transport.take()->chords.size() >= 9;
            },
            30s));
        transport.stop_recording();
        const std::size_t more_xruns = keyboard.client().xruns() - xruns;
        if (more_xruns > 0) {
            why += "take " + std::to_string(played + 1) + ": " + std::to_string(more_xruns) +
                   " xruns\n";
            continue;
        }
        RecordProperty("takes_played_again", played);
        const std::optional<RecordedTake> take = transport.take();
        ASSERT_TRUE(take);
        EXPECT_EQ(take->melody.size(), 16u);
        EXPECT_EQ(take->melody_source, keyboard.port_name());
        EXPECT_EQ(take->bpm, rehearsal.accompanist()->control("tempo"));
        // The live take starts when recording began: the first note came after it.
        EXPECT_GT(take->melody.front().on, 0.0);
        for (std::size_t i = 1; i < take->melody.size(); ++i)
            EXPECT_NEAR(take->melody[i].on - take->melody[i - 1].on, 0.6, 0.001);

        const Transport::Monitor seen = transport.monitor(5.0);
        EXPECT_FALSE(seen.human.empty());
        for (const midi::Note& n : seen.human)
            EXPECT_GE(n.off, seen.now - 5.0);
        const TakeFiles files = transport.export_take(dir / "live");
        EXPECT_TRUE(std::filesystem::is_regular_file(files.midi));
        return;
    }
    ADD_FAILURE() << "no take without an xrun within the budget:\n" << why;
}

TEST_F(TransportTest, StopSilencesThePlayerAndItsChords) {
    Rehearsal rehearsal(demo_session(melody(), suffix), options());
    Transport transport(rehearsal);
    ASSERT_TRUE(transport.has_player());
    EXPECT_FALSE(transport.playing());
    EXPECT_THROW(transport.export_take(dir / "none"), std::logic_error);
    transport.play(0.3);
    ASSERT_TRUE(eventually([&] { return transport.playing(); }));
    ASSERT_TRUE(eventually([&] { return rehearsal.accompanist()->control("bar") >= 2.0f; }, 30s));
    transport.stop();
    ASSERT_TRUE(eventually([&] { return !transport.playing(); }));
    EXPECT_TRUE(rehearsal.player()->stopped());
    // With the human silent, the accompanist's phrase ends (two bars of silence) and it rests.
    EXPECT_TRUE(eventually([&] { return rehearsal.accompanist()->control("bar") == 0.0f; }, 30s));
    transport.reset_phrase();
    EXPECT_TRUE(eventually([&] {
        transport.poll();
        return rehearsal.accompanist()->control("reset") == 0.0f;
    }));
}

} // namespace
} // namespace duet::engine::test
