// The lead a cue stream carries (midi::cue_lead), on streams worked by hand.
#include "midi/cue_lead.hpp"

#include <array>
#include <vector>

#include <gtest/gtest.h>

namespace duet::midi {
namespace {

MidiEvent message(std::uint32_t frame, std::uint8_t status, std::uint8_t a, std::uint8_t b) {
    MidiEvent e;
    e.frame = frame;
    e.size = 3;
    e.bytes = {status, a, b};
    return e;
}

TEST(CueLead, MillisecondsAreRoundedUpAndBounded) {
    EXPECT_EQ(cue_lead::milliseconds(0.0), 0);
    EXPECT_EQ(cue_lead::milliseconds(-1.0), 0);
    EXPECT_EQ(cue_lead::milliseconds(0.964), 964);  // not 965 for a float's last bit
    EXPECT_EQ(cue_lead::milliseconds(0.9641), 965); // never promised later than it was sent
    EXPECT_EQ(cue_lead::milliseconds(static_cast<float>(0.1)), 100);
    EXPECT_EQ(cue_lead::milliseconds(20.0), 16383);
}

// Two chords on channel 2: C E G at frame 10 (after a release at 10), G B D at 300. 964 ms is
// 7 · 128 + 68: CC 16 = 7, CC 48 = 68 before each chord.
TEST(CueLead, EachChordGetsItsLeadJustBeforeItsFirstNote) {
    const std::vector<MidiEvent> cues = {message(10, 0x81, 55, 0),  message(10, 0x91, 48, 80),
                                         message(10, 0x91, 52, 80), message(10, 0x91, 55, 80),
                                         message(200, 0x81, 48, 0), message(300, 0x91, 55, 80),
                                         message(300, 0x91, 59, 80)};
    std::array<MidiEvent, 16> out{};
    std::size_t dropped = 0;
    const std::size_t n = cue_lead::stamp(cues, 0.964, out, dropped);
    const std::vector<MidiEvent> expected = {
        message(10, 0x81, 55, 0),   message(10, 0xB1, 16, 7),  message(10, 0xB1, 48, 68),
        message(10, 0x91, 48, 80),  message(10, 0x91, 52, 80), message(10, 0x91, 55, 80),
        message(200, 0x81, 48, 0),  message(300, 0xB1, 16, 7), message(300, 0xB1, 48, 68),
        message(300, 0x91, 55, 80), message(300, 0x91, 59, 80)};
    EXPECT_EQ(std::vector<MidiEvent>(out.begin(), out.begin() + static_cast<long>(n)), expected);
    EXPECT_EQ(dropped, 0u);
}

// Room for the first chord's pair and two notes only: its third note is dropped, and the second
// chord, which cannot have its pair, is dropped whole rather than sent without its lead.
TEST(CueLead, WithoutRoomAChordIsNeverSentWithoutItsLead) {
    const std::vector<MidiEvent> cues = {message(0, 0x90, 60, 80), message(0, 0x90, 64, 80),
                                         message(0, 0x90, 67, 80), message(9, 0x90, 62, 80)};
    std::array<MidiEvent, 4> out{};
    std::size_t dropped = 0;
    const std::size_t n = cue_lead::stamp(cues, 0.5, out, dropped);
    ASSERT_EQ(n, 4u);
    EXPECT_EQ(out[0], message(0, 0xB0, 16, 3)); // 500 = 3 · 128 + 116
    EXPECT_EQ(out[1], message(0, 0xB0, 48, 116));
    EXPECT_EQ(out[3], message(0, 0x90, 64, 80));
    EXPECT_EQ(dropped, 2u);
}

TEST(CueLead, TheReaderTakesAWholePairAndIgnoresEverythingElse) {
    cue_lead::Reader reader;
    EXPECT_FALSE(reader.lead());
    EXPECT_FALSE(reader.read(message(0, 0x90, 60, 80)));
    EXPECT_FALSE(reader.read(message(0, 0xB0, 7, 100))); // volume: not the lead
    EXPECT_TRUE(reader.read(message(0, 0xB0, 48, 5)));   // an LSB without its MSB: no value
    EXPECT_FALSE(reader.lead());
    EXPECT_TRUE(reader.read(message(0, 0xB3, 16, 7)));
    EXPECT_FALSE(reader.lead()); // half a pair
    EXPECT_TRUE(reader.read(message(0, 0xB3, 48, 68)));
    ASSERT_TRUE(reader.lead());
    EXPECT_DOUBLE_EQ(*reader.lead(), 0.964);
    // A stamp written and read back gives the lead rounded up to the millisecond.
    std::array<MidiEvent, 8> out{};
    std::size_t dropped = 0;
    const std::vector<MidiEvent> chord = {message(4, 0x90, 60, 80)};
    const std::size_t n = cue_lead::stamp(chord, 0.2504, out, dropped);
    for (std::size_t i = 0; i < n; ++i)
        reader.read(out[i]);
    EXPECT_DOUBLE_EQ(*reader.lead(), 0.251);
}

// A retime of the stroke due in 963.6 ms to 1001.4 ms, at frame 40 on channel 3: from rounds to
// 964 = 7 · 128 + 68 (CC 17 = 7, CC 49 = 68), to to 1001 = 7 · 128 + 105 (CC 18, CC 50).
TEST(CueRetime, ItIsWrittenAsTwoPairsAndReadBackWhole) {
    std::array<MidiEvent, 4> out{};
    ASSERT_EQ(cue_lead::write_retime({0.9636, 1.0014}, 40, 3, out), 4u);
    const std::array<std::array<std::uint8_t, 3>, 4> expected = {
        {{0xB3, 17, 7}, {0xB3, 49, 68}, {0xB3, 18, 7}, {0xB3, 50, 105}}};
    for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_EQ(out[i].frame, 40u);
        EXPECT_EQ(out[i].bytes[0], expected[i][0]) << i;
        EXPECT_EQ(out[i].bytes[1], expected[i][1]) << i;
        EXPECT_EQ(out[i].bytes[2], expected[i][2]) << i;
    }
    cue_lead::Reader reader;
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_TRUE(reader.read(out[i]));
        EXPECT_FALSE(reader.take_retime()) << "complete only with its last controller";
    }
    EXPECT_TRUE(reader.read(out[3]));
    const auto r = reader.take_retime();
    ASSERT_TRUE(r);
    EXPECT_DOUBLE_EQ(r->from, 0.964);
    EXPECT_DOUBLE_EQ(r->to, 1.001);
    EXPECT_FALSE(reader.take_retime()) << "taken once";
    EXPECT_FALSE(reader.lead()) << "a retime is no lead";
    // No room: nothing written.
    std::array<MidiEvent, 3> small{};
    EXPECT_EQ(cue_lead::write_retime({0.5, 0.6}, 0, 0, small), 0u);
}

TEST(CueRetime, AHalfRetimeOrAStrayPairIsNone) {
    std::array<MidiEvent, 4> out{};
    ASSERT_EQ(cue_lead::write_retime({0.5, 0.6}, 0, 0, out), 4u);
    cue_lead::Reader reader;
    // The `to` pair without its `from`: nothing.
    reader.read(out[2]);
    reader.read(out[3]);
    EXPECT_FALSE(reader.take_retime());
    // A `from` MSB followed by the `to` LSB: the pair is broken, nothing.
    reader.read(out[0]);
    reader.read(out[3]);
    EXPECT_FALSE(reader.take_retime());
    // A lead pair between the two halves leaves both whole.
    reader.read(out[0]);
    reader.read(out[1]);
    reader.read(message(0, 0xB0, 16, 1));
    reader.read(message(0, 0xB0, 48, 0));
    reader.read(out[2]);
    reader.read(out[3]);
    const auto r = reader.take_retime();
    ASSERT_TRUE(r);
    EXPECT_DOUBLE_EQ(r->from, 0.5);
    EXPECT_DOUBLE_EQ(r->to, 0.6);
    ASSERT_TRUE(reader.lead());
    EXPECT_DOUBLE_EQ(*reader.lead(), 0.128);
}

} // namespace
} // namespace duet::midi
