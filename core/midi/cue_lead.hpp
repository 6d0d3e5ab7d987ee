#pragma once

#include "midi/midi_event.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace duet::midi {

/// The lead a cue stream carries: how long before its sound each cue arrives, so that whoever
/// plays the cues (the robot) strikes exactly when the sender (the accompanist) meant, in any
/// host, without a second setting that must be kept equal by hand.
///
/// Plain MIDI, so that the cue stream stays patchable and recordable: before each group of
/// note-ons (the notes of one chord, at one frame) the sender puts the lead in milliseconds as a
/// 14-bit controller pair on the cue's channel, General Purpose Controller 1: CC 16 the high
/// seven bits, then CC 48 the low seven (MIDI 1.0's MSB/LSB pairing). A synth given the stream
/// ignores these controllers; a reader that sees none falls back on its own setting.
namespace cue_lead {

inline constexpr std::uint8_t msb_controller = 16; ///< General Purpose Controller 1, MSB
inline constexpr std::uint8_t lsb_controller = 48; ///< its LSB
inline constexpr double max_seconds = 16.383;      ///< the largest lead the pair holds

/// The lead in whole milliseconds, rounded up (a cue is never promised later than it was sent
/// early), within 0..16383.
std::uint16_t milliseconds(double seconds) noexcept;

/// Copies `cues` into `out`, with the lead's controller pair on the channel of each note-on
/// group, at its frame, just before the group's first note-on. Returns the events written; what
/// does not fit is left out whole (a group never loses its lead): `dropped` counts those events.
std::size_t stamp(std::span<const MidiEvent> cues, double lead_seconds, std::span<MidiEvent> out,
                  std::size_t& dropped) noexcept;

/// Reads the lead off a cue stream, message by message. Real-time safe.
class Reader {
public:
    /// Takes one message; returns true when it was one of the lead's controllers.
    bool read(const MidiEvent& event) noexcept;
    /// The lead last carried, s, once a whole pair has been read; none before.
    [[nodiscard]] std::optional<double> lead() const noexcept;

private:
    int msb_ = -1;
    int value_ms_ = -1;
};

} // namespace cue_lead
} // namespace duet::midi
