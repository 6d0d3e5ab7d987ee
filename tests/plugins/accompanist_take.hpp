#pragma once
// The take both accompanist host tests play, and the chords it must bring, worked by hand as in
// tests/core/accompany/engine_test.cpp.
//
// 120 BPM in 4/4 at 48 kHz: a beat is 0.5 s = 24000 frames, a bar 2 s = 96000 frames. The melody
// is C E G C | C E G C | G B D G in quarter notes, each held 0.9 of its beat (21600 frames). Its
// first note-on is beat 1 of bar 1 (frame `first`), so the bar lines fall at first + 96000 (b − 1)
// exactly (the onsets fall on the tempo prior's beats, so the tracker never corrects it). With
// the template baseline the chords are, by the sliding window (Eq. 12):
//   bar 2: C from bar 1 (C E G C covers C major best), keys C3 E3 G3 = 48 52 55;
//   bar 3: C from bar 2, 48 52 55;
//   bar 4: G from bar 3 (G B D G), keys G3 B3 D4 = 55 59 62;
//   bar 5: bar 4 is silent, so it rests; the silence then ends the phrase.
// Every bar has pitch variation τ = 4, so CK = 1 + ⌊4/9⌋ + 2⌊4/13⌋ = 1 stroke, on the bar line.
// Each stroke is released release_gap = 20 ms = 960 frames before the next bar line, so that
// the next stroke (or the silence) finds it ended. Velocity 80, channel 1 (status 0x90 / 0x80).
#include <array>
#include <cstdint>
#include <ostream>
#include <vector>

namespace duet::test::accompanist_take {

constexpr double sample_rate = 48000.0;
constexpr float tempo_bpm = 120.0f;
constexpr std::int64_t beat = 24000;
constexpr std::int64_t bar = 4 * beat;
constexpr std::int64_t held = beat * 9 / 10;
constexpr std::int64_t release_gap = 960;
constexpr std::uint8_t velocity = 80;

constexpr std::array<std::uint8_t, 12> melody_keys = {60, 64, 67, 72, 60, 64,
                                                      67, 72, 67, 71, 74, 79};

/// A MIDI message at a frame (absolute, or relative to the melody's first note).
struct Event {
    std::int64_t frame = 0;
    std::array<std::uint8_t, 3> bytes{};
    bool on() const { return (bytes[0] & 0xF0) == 0x90 && bytes[2] > 0; }
    friend bool operator==(const Event&, const Event&) = default;
};

inline std::ostream& operator<<(std::ostream& out, const Event& e) {
    return out << "{" << e.frame << ": " << std::hex << int(e.bytes[0]) << std::dec << " "
               << int(e.bytes[1]) << " " << int(e.bytes[2]) << "}";
}

/// The melody's note-ons and note-offs (velocity 90), its first note-on at `first`, every key
/// moved by `transpose` semitones.
inline std::vector<Event> melody(std::int64_t first, int transpose = 0) {
    std::vector<Event> events;
    for (std::size_t i = 0; i < melody_keys.size(); ++i) {
        const auto key = static_cast<std::uint8_t>(melody_keys[i] + transpose);
        const std::int64_t on = first + static_cast<std::int64_t>(i) * beat;
        events.push_back({on, {0x90, key, 90}});
        events.push_back({on + held, {0x80, key, 0}});
    }
    return events;
}

/// The chord keys of bars 2, 3 and 4 in C at octave 3.
constexpr std::array<std::array<std::uint8_t, 3>, 3> chord_keys_in_c = {
    {{48, 52, 55}, {48, 52, 55}, {55, 59, 62}}};

/// The chord events, in the order the plugin writes them, for a take whose first note is at
/// `first`: each stroke `delay` frames after its bar line (the cue lead, in bar-line mode, where
/// the chord is decided on the line and sounds `lead` later) and released 960 frames before the
/// next line (the release is planned from the next line, not from the stroke); keys moved by
/// `transpose` semitones.
inline std::vector<Event> chords(std::int64_t first, std::int64_t delay = 0, int transpose = 0) {
    std::vector<Event> events;
    for (std::size_t b = 0; b < chord_keys_in_c.size(); ++b) {
        const std::int64_t line = first + static_cast<std::int64_t>(b + 1) * bar;
        for (std::uint8_t key : chord_keys_in_c[b])
            events.push_back(
                {line + delay, {0x90, static_cast<std::uint8_t>(key + transpose), velocity}});
        for (std::uint8_t key : chord_keys_in_c[b])
            events.push_back(
                {line + bar - release_gap, {0x80, static_cast<std::uint8_t>(key + transpose), 0}});
    }
    return events;
}

/// A cue stream as the accompanist writes it: `notes` with each chord (the note-ons of one frame
/// and channel) preceded by its lead, `lead_ms`, as controllers 16 (high seven bits) and 48 (low
/// seven) on the chord's channel at the chord's frame.
inline std::vector<Event> with_lead(const std::vector<Event>& notes, int lead_ms) {
    std::vector<Event> out;
    bool open = false;
    std::int64_t frame = 0;
    for (const Event& e : notes) {
        if (e.on() && (!open || e.frame != frame)) {
            const auto status = static_cast<std::uint8_t>(0xB0 | (e.bytes[0] & 0x0F));
            out.push_back({e.frame, {status, 16, static_cast<std::uint8_t>(lead_ms >> 7)}});
            out.push_back({e.frame, {status, 48, static_cast<std::uint8_t>(lead_ms & 0x7F)}});
            open = true;
            frame = e.frame;
        } else if (!e.on() && e.frame != frame) {
            open = false;
        }
        out.push_back(e);
    }
    return out;
}

/// `events` with every frame moved by `by`.
inline std::vector<Event> shifted(std::vector<Event> events, std::int64_t by) {
    for (Event& e : events)
        e.frame += by;
    return events;
}

} // namespace duet::test::accompanist_take
