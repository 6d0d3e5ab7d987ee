#include "midi/cue_lead.hpp"

#include <cmath>

namespace duet::midi::cue_lead {

namespace {

constexpr std::uint8_t note_on_status = 0x90;
constexpr std::uint8_t control_status = 0xB0;

bool is_note_on(const MidiEvent& e) noexcept {
    return e.size == 3 && (e.bytes[0] & 0xF0) == note_on_status && e.bytes[2] > 0;
}

MidiEvent controller(std::uint32_t frame, std::uint8_t channel, std::uint8_t number,
                     std::uint8_t value) noexcept {
    MidiEvent e;
    e.frame = frame;
    e.size = 3;
    e.bytes = {static_cast<std::uint8_t>(control_status | channel), number, value};
    return e;
}

static_assert(lsb_controller == msb_controller + 32 && retime_from_lsb == retime_from_msb + 32 &&
              retime_to_lsb == retime_to_msb + 32);

/// A 14-bit value as MIDI 1.0 pairs it: `msb` with its high seven bits, then msb + 32 with its
/// low seven, at `frame` on `channel`, into out[0] and out[1].
void write_pair(MidiEvent* out, std::uint32_t frame, std::uint8_t channel, std::uint8_t msb,
                int value) noexcept {
    out[0] = controller(frame, channel, msb, static_cast<std::uint8_t>((value >> 7) & 0x7F));
    out[1] = controller(frame, channel, static_cast<std::uint8_t>(msb + 32),
                        static_cast<std::uint8_t>(value & 0x7F));
}

} // namespace

std::uint16_t milliseconds(double seconds) noexcept {
    if (!(seconds > 0.0))
        return 0;
    if (seconds >= max_seconds)
        return 16383;
    // Rounded up, but not for a float's last bits (under a microsecond): 0.964 s is 964 ms.
    return static_cast<std::uint16_t>(std::ceil(seconds * 1000.0 - 1e-3));
}

std::size_t stamp(std::span<const MidiEvent> cues, double lead_seconds, std::span<MidiEvent> out,
                  std::size_t& dropped) noexcept {
    const std::uint16_t ms = milliseconds(lead_seconds);
    std::size_t n = 0;
    bool group_open = false;
    std::uint32_t group_frame = 0;
    std::uint8_t group_channel = 0;
    for (const MidiEvent& e : cues) {
        if (is_note_on(e)) {
            const std::uint8_t channel = e.bytes[0] & 0x0F;
            const bool new_group =
                !group_open || e.frame != group_frame || channel != group_channel;
            if (new_group) {
                if (out.size() - n < 3) { // the pair and this note, or nothing of the group
                    ++dropped;
                    group_open = false;
                    continue;
                }
                write_pair(&out[n], e.frame, channel, msb_controller, ms);
                n += 2;
                group_open = true;
                group_frame = e.frame;
                group_channel = channel;
            }
        } else {
            group_open = group_open && e.frame == group_frame;
        }
        if (n == out.size()) {
            ++dropped;
            continue;
        }
        out[n++] = e;
    }
    return n;
}

std::size_t write_retime(const Retime& retime, std::uint32_t frame, std::uint8_t channel,
                         std::span<MidiEvent> out) noexcept {
    if (out.size() < retime_events)
        return 0;
    const auto ms = [](double seconds) {
        if (!(seconds > 0.0))
            return 0;
        if (seconds >= max_seconds)
            return 16383;
        return static_cast<int>(std::lround(seconds * 1000.0));
    };
    const auto c = static_cast<std::uint8_t>(channel & 0x0F);
    write_pair(&out[0], frame, c, retime_from_msb, ms(retime.from));
    write_pair(&out[2], frame, c, retime_to_msb, ms(retime.to));
    return retime_events;
}

bool Reader::read(const MidiEvent& event) noexcept {
    if (event.size != 3 || (event.bytes[0] & 0xF0) != control_status)
        return false;
    const std::uint8_t number = event.bytes[1];
    const int value = event.bytes[2] & 0x7F;
    if (number == retime_from_msb || number == retime_to_msb) {
        retime_msb_ = value;
        retime_pair_ = number;
        if (number == retime_from_msb)
            from_ms_ = -1; // a new retime begins
        return true;
    }
    if (number == retime_from_lsb || number == retime_to_lsb) {
        const bool paired = retime_msb_ >= 0 && retime_pair_ + 32 == number;
        const int ms = paired ? (retime_msb_ << 7) | value : -1;
        retime_msb_ = -1;
        if (number == retime_from_lsb) {
            from_ms_ = ms;
        } else {
            if (ms >= 0 && from_ms_ >= 0)
                retime_ = Retime{from_ms_ / 1000.0, ms / 1000.0};
            from_ms_ = -1;
        }
        return true;
    }
    if (event.bytes[1] == msb_controller) {
        msb_ = event.bytes[2] & 0x7F;
        return true;
    }
    if (event.bytes[1] == lsb_controller) {
        if (msb_ >= 0)
            value_ms_ = (msb_ << 7) | (event.bytes[2] & 0x7F);
        msb_ = -1;
        return true;
    }
    return false;
}

std::optional<Retime> Reader::take_retime() noexcept {
    std::optional<Retime> r = retime_;
    retime_.reset();
    return r;
}

std::optional<double> Reader::lead() const noexcept {
    if (value_ms_ < 0)
        return std::nullopt;
    return value_ms_ / 1000.0;
}

} // namespace duet::midi::cue_lead
