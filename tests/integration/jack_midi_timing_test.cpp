// End to end through a private jackd (dummy backend, 48 kHz, 256-frame periods): MidiPlayer plays a
// timed sequence into MidiRecorder, which must see every event, in order, bytes intact, at exactly
// the frame it was scheduled for.
#include "jack/midi_player.hpp"
#include "jack/midi_recorder.hpp"
#include "support/eventually.hpp"
#include "support/jack_server.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace duet::jack {
namespace {

// Frame offsets from the start, 50 events over 64 periods of 256 frames. Period k holds offsets
// 256k .. 256k+255; the comments give k and where in it the events fall.
const std::vector<std::uint32_t> offsets = {
    0,     1,     1,     100,   255, // k=0: first frame, two events on one frame, last frame
    256,   300,   511,               // k=1: first and last frame (k=2 stays empty)
    800,   801,   802,   1023,       // k=3 (768..1023): three adjacent frames, last frame
    1024,  1279,                     // k=4 (1024..1279): first and last frame
    1317,                            // k=5 (1280..1535)
    2000,  2047,  2048,              // k=7 (1792..2047) up to its last frame, k=8's first
    3001,                            // k=11 (2816..3071)
    3333,  3500,                     // k=13 (3328..3583)
    4095,  4096,  4097,              // k=15's last frame, k=16's first two
    5120,                            // k=20's first frame
    6000,  6001,  6143,              // k=23 (5888..6143), ending on its last frame
    7777,                            // k=30 (7680..7935)
    8191,  8192,                     // k=31's last frame, k=32's first
    9000,  9100,  9200,  9215,       // k=35 (8960..9215): four events, the last on its last frame
    10000,                           // k=39 (9984..10239)
    10240, 10241, 10495,             // k=40 (10240..10495): first, second and last frame
    11111,                           // k=43 (11008..11263)
    12000,                           // k=46 (11776..12031)
    12287, 12288,                    // k=47's last frame, k=48's first
    13000, 13001, 13002, 13003,      // k=50 (12800..13055)
    14335,                           // k=55's last frame (14080..14335)
    15000,                           // k=58 (14848..15103)
    16383,                           // k=63's last frame (16128..16383)
};

// Event i carries bytes that tell it apart from every other: mostly note-ons on channel i mod 16
// with key 30 + i and velocity 2i + 1; every tenth a 2-byte program change, program i; every tenth
// (from the ninth) a 1-byte MIDI clock.
std::vector<MidiEvent> sequence() {
    std::vector<MidiEvent> events;
    for (std::uint32_t i = 0; i < offsets.size(); ++i) {
        const auto channel = static_cast<std::uint8_t>(i % 16);
        const auto n = static_cast<std::uint8_t>(i);
        if (i % 10 == 4)
            events.push_back({offsets[i], 2, {static_cast<std::uint8_t>(0xC0 | channel), n, 0}});
        else if (i % 10 == 9)
            events.push_back({offsets[i], 1, {0xF8, 0, 0}});
        else
            events.push_back(
                {offsets[i],
                 3,
                 {static_cast<std::uint8_t>(0x90 | channel), static_cast<std::uint8_t>(30 + n),
                  static_cast<std::uint8_t>(2 * n + 1)}});
    }
    return events;
}

/// How many takes a timing test plays before it gives up on finding one without an xrun.
constexpr int kTakeAttempts = 8;

class MidiTiming : public ::testing::Test {
protected:
    MidiTiming() {
        player.client().connect(player.port_name(), recorder.port_name());
        // Start only once the server's graph holds the connection, or the first events could go
        // out before the recorder is listening.
        EXPECT_TRUE(test::eventually(
            [&] { return player.client().connected(player.port_name(), recorder.port_name()); }));
    }

    // One playback as the recorder saw it, with what the clients and the server counted meanwhile.
    struct Take {
        std::vector<MidiEvent> recorded; ///< the sequence's events (the releases left out)
        /// Note-offs the player wrote first when it restarted: one per note-on of the previous
        /// playback, which left them sounding (the table has no note-offs of its own).
        std::vector<MidiEvent> released;
        jack_nframes_t start = 0;
        std::size_t xruns = 0;
        std::size_t late = 0;
        std::size_t dropped = 0;
        std::size_t overflowed = 0;
        std::size_t rejected = 0;
    };

    // Asks for a playback with `start_request`, waits until the player has finished and then
    // another 8 periods (so the recorder has had the last event and an xrun in the last periods
    // has been reported), and returns what arrived.
    template <class StartRequest>
    Take play(StartRequest start_request) {
        const std::size_t xruns = recorder.client().xruns();
        const std::size_t late = player.late_events();
        const std::size_t dropped = player.dropped_events();
        const std::size_t overflowed = recorder.overflowed();
        const std::size_t rejected = recorder.rejected();
        const std::uint32_t playbacks = player.playbacks();
        start_request();
        EXPECT_TRUE(test::eventually([&] {
            return player.playbacks() == playbacks + 1 && player.finished();
        })) << "the player did not finish: "
            << player.events_played() << " of " << offsets.size() << " events played";
        const jack_nframes_t settled = player.client().frame_time() + 8 * server.period();
        EXPECT_TRUE(test::eventually([&] {
            return static_cast<std::int32_t>(player.client().frame_time() - settled) >= 0;
        }));
        Take take;
        take.start = player.start_frame().value_or(0);
        for (const MidiEvent& e : recorder.drain())
            ((e.bytes[0] & 0xF0) == 0x80 ? take.released : take.recorded).push_back(e);
        take.xruns = recorder.client().xruns() - xruns;
        take.late = player.late_events() - late;
        take.dropped = player.dropped_events() - dropped;
        take.overflowed = recorder.overflowed() - overflowed;
        take.rejected = recorder.rejected() - rejected;
        return take;
    }

    // Plays until a take has no xrun and returns it. JACK keeps time sample-accurately only in
    // periods without xruns: in one, a client running late reads the next period's frame time or
    // misses a period. A shared, loaded test machine has the odd xrun, so such a take is played
    // again; what is asserted is only ever asserted on an xrun-free take.
    template <class StartRequest>
    Take play_without_xruns(StartRequest start_request) {
        std::vector<std::size_t> xruns;
        for (int attempt = 0; attempt < kTakeAttempts; ++attempt) {
            Take take = play(start_request);
            if (take.xruns == 0)
                return take;
            xruns.push_back(take.xruns);
        }
        ADD_FAILURE() << "every one of " << kTakeAttempts << " takes overlapped xruns (counts "
                      << ::testing::PrintToString(xruns) << "); the machine is too loaded";
        return {};
    }

    static void expect_on_schedule(const Take& take) {
        const std::vector<MidiEvent> sent = sequence();
        ASSERT_EQ(take.recorded.size(), sent.size());
        for (std::size_t i = 0; i < sent.size(); ++i) {
            SCOPED_TRACE("event " + std::to_string(i));
            // Frame times wrap at 2^32; the unsigned difference is the offset from the start.
            EXPECT_EQ(take.recorded[i].frame - take.start, sent[i].frame);
            EXPECT_EQ(take.recorded[i].size, sent[i].size);
            EXPECT_EQ(take.recorded[i].bytes, sent[i].bytes);
        }
        EXPECT_EQ(take.late, 0u);
        EXPECT_EQ(take.dropped, 0u);
        EXPECT_EQ(take.overflowed, 0u);
        EXPECT_EQ(take.rejected, 0u);
    }

    test::JackServer server;
    MidiPlayer player{sequence(), server.client_name("player"), server.name()};
    MidiRecorder recorder{256, server.client_name("recorder"), server.name()};
};

TEST(MidiTimingTable, IsFiftySortedEventsEndingInPeriod63) {
    // Guards the table above: 50 events, sorted, ending in period 63.
    ASSERT_EQ(offsets.size(), 50u);
    for (std::size_t i = 1; i < offsets.size(); ++i)
        EXPECT_LE(offsets[i - 1], offsets[i]);
    EXPECT_EQ(offsets.back() / 256, 63u);
}

TEST_F(MidiTiming, EventsStartingAtTheNextPeriodArriveOnTheirExactFrames) {
    ASSERT_EQ(server.period(), 256u);
    expect_on_schedule(play_without_xruns([&] { player.start_next_period(); }));
}

TEST_F(MidiTiming, EventsStartingAtAChosenFrameArriveOnTheirExactFrames) {
    // One second ahead (48000 frames) plus 77, so offset 0 falls 77 frames into some period,
    // not on a period's first frame as in the test above.
    jack_nframes_t chosen = 0;
    const Take take = play_without_xruns([&] {
        chosen = player.client().frame_time() + 48000 + 77;
        player.start_at(chosen);
    });
    EXPECT_EQ(take.start, chosen);
    expect_on_schedule(take);
}

TEST_F(MidiTiming, PlayingAgainRestartsTheSequenceFromTheNewStart) {
    const Take first = play([&] { player.start_next_period(); });
    const Take again = play_without_xruns([&] { player.start_next_period(); });
    // The second take began after the first had ended, and its events follow its own start.
    EXPECT_GT(static_cast<std::int32_t>(again.start - (first.start + offsets.back())), 0);
    expect_on_schedule(again);
    // The first left its 40 note-ons sounding: the restart released them at its first frame.
    EXPECT_TRUE(first.released.empty());
    ASSERT_EQ(again.released.size(), 40u);
    for (const MidiEvent& off : again.released)
        EXPECT_EQ(off.frame, again.start);
}

TEST_F(MidiTiming, AStartAlreadyPastPlaysEveryDueEventAtOnceAndCountsItLate) {
    // A first take starting at S plays its last event (offset 16383) in some period; a start
    // request made after it finished is taken up by a later period, starting at P > S + 16383.
    // Starting again at S then makes every event due before P: all 50 are written on P's first
    // frame, in order, and counted late.
    const Take first = play([&] { player.start_next_period(); });
    const Take again = play_without_xruns([&] { player.start_at(first.start); });
    ASSERT_EQ(again.recorded.size(), offsets.size());
    EXPECT_EQ(again.late, 50u);
    const jack_nframes_t period_start = again.recorded[0].frame;
    EXPECT_GT(period_start - first.start, 16383u);
    const std::vector<MidiEvent> sent = sequence();
    for (std::size_t i = 0; i < sent.size(); ++i) {
        SCOPED_TRACE("event " + std::to_string(i));
        EXPECT_EQ(again.recorded[i].frame, period_start);
        EXPECT_EQ(again.recorded[i].bytes, sent[i].bytes);
    }
}

TEST(MidiPlayerStop, ReleasesEverySoundingNoteAtOnceAndPlaysNothingMore) {
    // Twenty note-ons half a second apart (keys 40..59, channels 0..3), no note-offs; stopped
    // after the third, the player must write one note-off for each note-on it wrote, all on the
    // first frame of one period after the last note-on, and then nothing more.
    test::JackServer server;
    std::vector<MidiEvent> events;
    for (std::uint32_t i = 0; i < 20; ++i)
        events.push_back(
            {i * 24000,
             3,
             {static_cast<std::uint8_t>(0x90 | (i % 4)), static_cast<std::uint8_t>(40 + i), 100}});
    // A take in which either client had an xrun is played again (kTakeAttempts in all): in a cycle
    // a client misses, the MIDI written in it is lost (a JACK MIDI buffer lasts one cycle), and on
    // a loaded machine the recorder once missed one of the six events so.
    std::vector<MidiEvent> recorded;
    std::size_t played = 0;
    jack_nframes_t start = 0;
    int takes = 0;
    for (bool clean = false; !clean; ++takes) {
        ASSERT_LT(takes, kTakeAttempts)
            << "every take overlapped an xrun; the machine is too loaded";
        MidiPlayer player{events, server.client_name("player" + std::to_string(takes)),
                          server.name()};
        MidiRecorder recorder{256, server.client_name("recorder" + std::to_string(takes)),
                              server.name()};
        player.client().connect(player.port_name(), recorder.port_name());
        ASSERT_TRUE(test::eventually(
            [&] { return player.client().connected(player.port_name(), recorder.port_name()); }));
        EXPECT_FALSE(player.stopped());
        player.start_next_period();
        ASSERT_TRUE(test::eventually([&] { return player.events_played() >= 3; }));
        player.stop();
        ASSERT_TRUE(test::eventually([&] { return player.stopped(); }));
        EXPECT_TRUE(player.finished());
        played = player.events_played();
        ASSERT_LT(played, events.size())
            << "the stop came after the end; the machine is too loaded";
        // Past where the whole sequence would have ended, and a few periods more.
        start = *player.start_frame();
        const jack_nframes_t end = start + events.back().frame + 8 * server.period();
        ASSERT_TRUE(test::eventually(
            [&] { return static_cast<std::int32_t>(player.client().frame_time() - end) >= 0; }));
        recorded = recorder.drain();
        clean = player.client().xruns() == 0 && recorder.client().xruns() == 0;
    }
    ASSERT_EQ(recorded.size(), 2 * played);
    for (std::size_t i = 0; i < played; ++i)
        EXPECT_EQ(recorded[i].bytes, events[i].bytes) << "event " << i;
    const jack_nframes_t released = recorded[played].frame;
    EXPECT_GT(static_cast<std::int32_t>(released - recorded[played - 1].frame), 0);
    EXPECT_EQ((released - start) % server.period(), 0u)
        << "the note-offs fall on a period's first frame";
    std::vector<std::uint8_t> keys;
    for (std::size_t i = played; i < recorded.size(); ++i) {
        EXPECT_EQ(recorded[i].frame, released);
        EXPECT_EQ(recorded[i].bytes[0] & 0xF0, 0x80);
        EXPECT_EQ(recorded[i].bytes[0] & 0x0F, recorded[i].bytes[1] % 4) << "its note-on's channel";
        keys.push_back(recorded[i].bytes[1]);
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 0; i < played; ++i)
        EXPECT_EQ(keys[i], 40 + i);
}

TEST(MidiPlayer, RejectsUnsortedEvents) {
    const std::vector<MidiEvent> events = {{10, 1, {0xF8, 0, 0}}, {9, 1, {0xF8, 0, 0}}};
    EXPECT_THROW(MidiPlayer(events, "player", "duet-test-never-opened"), std::invalid_argument);
}

TEST(MidiPlayer, RejectsEventsThatAreNotShortMessages) {
    const std::vector<MidiEvent> events = {{0, 0, {}}};
    EXPECT_THROW(MidiPlayer(events, "player", "duet-test-never-opened"), std::invalid_argument);
}

} // namespace
} // namespace duet::jack
