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

/// A new time for a stroke already cued: the arm needs a chord a long lead ahead to move to it,
/// but only its stroke's own lead to strike, so the sender may settle a stroke's time later than
/// its chord. The stroke due `from` s after the retime's frame now sounds `to` s after it. On the
/// stream: two more 14-bit pairs on the cue's channel at one frame, General Purpose Controller 2
/// (CC 17/49) holding `from` and 3 (CC 18/50) holding `to`, in milliseconds, rounded to the
/// nearest. A synth ignores them, a reader that does not know them keeps the stroke's first time.
struct Retime {
    double from = 0.0; ///< s after the retime's frame: when the stroke was due
    double to = 0.0;   ///< s after it: when it is due now
};

inline constexpr std::uint8_t retime_from_msb = 17; ///< General Purpose Controller 2, MSB
inline constexpr std::uint8_t retime_from_lsb = 49;
inline constexpr std::uint8_t retime_to_msb = 18; ///< General Purpose Controller 3, MSB
inline constexpr std::uint8_t retime_to_lsb = 50;
inline constexpr std::size_t retime_events = 4;

/// The four controllers of `retime` at `frame` on `channel` into `out` (at least retime_events
/// long; else nothing is written). Times are clamped to 0..max_seconds. Returns the count.
std::size_t write_retime(const Retime& retime, std::uint32_t frame, std::uint8_t channel,
                         std::span<MidiEvent> out) noexcept;

/// Reads the lead and the retimes off a cue stream, message by message. Real-time safe.
class Reader {
public:
    /// Takes one message; returns true when it was one of the lead's or a retime's controllers.
    bool read(const MidiEvent& event) noexcept;
    /// The lead last carried, s, once a whole pair has been read; none before.
    [[nodiscard]] std::optional<double> lead() const noexcept;
    /// The retime the last message completed (its `to` pair after a `from` pair), once.
    [[nodiscard]] std::optional<Retime> take_retime() noexcept;

private:
    int msb_ = -1;
    int value_ms_ = -1;
    int retime_msb_ = -1;          ///< the pending MSB of a retime's pair
    std::uint8_t retime_pair_ = 0; ///< which pair that MSB began (its MSB controller)
    int from_ms_ = -1;             ///< a retime's `from`, read, its `to` not yet
    std::optional<Retime> retime_;
};

} // namespace cue_lead
} // namespace duet::midi
