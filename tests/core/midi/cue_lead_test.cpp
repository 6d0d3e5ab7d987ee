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

} // namespace
} // namespace duet::midi
