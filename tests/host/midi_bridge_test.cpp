// duet::host's atom sequences for the audio thread: the host's clock as a time:Position, read back
// with LV2's own atom utilities.
#include "host/midi_bridge.hpp"
#include "host/urid_map.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <lv2/atom/util.h>
#include <lv2/midi/midi.h>
#include <lv2/time/time.h>

namespace duet::host {
namespace {

AtomUrids urids_of(UridMap& map) {
    return {map.map(LV2_ATOM__Sequence), map.map(LV2_ATOM__Chunk), map.map(LV2_MIDI__MidiEvent),
            map.map(LV2_ATOM__Object),   map.map(LV2_ATOM__Long),  map.map(LV2_ATOM__Float),
            map.map(LV2_TIME__Position), map.map(LV2_TIME__frame), map.map(LV2_TIME__speed)};
}

TEST(MidiBridge, APositionIsATimePositionObjectAtTheFirstFrame) {
    UridMap map;
    const AtomUrids urids = urids_of(map);
    std::vector<std::uint64_t> buffer(64);
    auto* sequence = reinterpret_cast<LV2_Atom_Sequence*>(buffer.data());
    const auto capacity = static_cast<std::uint32_t>(buffer.size() * sizeof(std::uint64_t));
    clear_input_sequence(sequence, urids);
    const std::int64_t frame = (std::int64_t{1} << 33) + 12345; // past 32 bits: a long session
    ASSERT_TRUE(append_position(sequence, capacity, frame, urids));

    int events = 0;
    LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
        ++events;
        EXPECT_EQ(event->time.frames, 0);
        ASSERT_EQ(event->body.type, urids.object);
        const auto* object = reinterpret_cast<const LV2_Atom_Object*>(&event->body);
        EXPECT_EQ(object->body.otype, urids.time_position);
        const LV2_Atom* frame_atom = nullptr;
        const LV2_Atom* speed_atom = nullptr;
        EXPECT_EQ(lv2_atom_object_get(object, urids.time_frame, &frame_atom, urids.time_speed,
                                      &speed_atom, 0),
                  2);
        ASSERT_NE(frame_atom, nullptr);
        ASSERT_NE(speed_atom, nullptr);
        ASSERT_EQ(frame_atom->type, urids.long_number);
        EXPECT_EQ(reinterpret_cast<const LV2_Atom_Long*>(frame_atom)->body, frame);
        ASSERT_EQ(speed_atom->type, urids.float_number);
        EXPECT_EQ(reinterpret_cast<const LV2_Atom_Float*>(speed_atom)->body, 1.0f);
    }
    EXPECT_EQ(events, 1);
}

TEST(MidiBridge, APositionThatDoesNotFitIsNotWritten) {
    UridMap map;
    const AtomUrids urids = urids_of(map);
    std::vector<std::uint64_t> buffer(8); // 64 bytes: the sequence's header and 48 more
    auto* sequence = reinterpret_cast<LV2_Atom_Sequence*>(buffer.data());
    clear_input_sequence(sequence, urids);
    EXPECT_FALSE(append_position(sequence, 64, 0, urids));
    EXPECT_EQ(sequence->atom.size, sizeof(LV2_Atom_Sequence_Body));
}

} // namespace
} // namespace duet::host
