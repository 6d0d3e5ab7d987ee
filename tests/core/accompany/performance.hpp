#pragma once
// Runs a melody through an accompany::Engine period by period, as a JACK host would, and keeps
// every event the engine writes with its absolute frame.

#include "accompany/engine.hpp"
#include "accompany/offline.hpp"
#include "midi/cue_lead.hpp"
#include "midi/note.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace duet::accompany::test {

/// The sample rate the engine tests play at.
constexpr double kRate = 48000.0;

struct TimedEvent {
    std::int64_t frame = 0;
    std::uint8_t status = 0, key = 0, velocity = 0;
    bool on() const { return (status & 0xF0) == 0x90 && velocity > 0; }
};

/// A retime on the cue output (midi::cue_lead::Retime) at its absolute frame.
struct TimedRetime {
    std::int64_t frame = 0;
    midi::cue_lead::Retime retime;
};

struct Performance {
    std::vector<TimedEvent> chords, cues; ///< note events only
    std::vector<TimedRetime> retimes;     ///< the cue output's retimes
    std::vector<BarReport> reports;
    std::vector<Status> status; ///< after each period
};

/// The note-on/off events of `notes` at frames of `sample_rate`, sorted.
inline std::vector<TimedEvent> note_events(const std::vector<midi::Note>& notes,
                                           double sample_rate) {
    std::vector<TimedEvent> events;
    for (const TimedMessage& m : to_messages(notes, sample_rate))
        events.push_back({m.frame, m.message.bytes[0], m.message.bytes[1], m.message.bytes[2]});
    return events;
}

/// Feeds `input` (absolute frames) to `engine` in periods of `period` frames (run_offline) until
/// `end_frame`; the input must end before it.
inline Performance perform(Engine& engine, const std::vector<TimedEvent>& input,
                           std::int64_t end_frame, std::uint32_t period = 64) {
    std::vector<TimedMessage> messages;
    for (const TimedEvent& e : input) {
        TimedMessage m;
        m.frame = e.frame;
        m.message.size = 3;
        m.message.bytes = {e.status, e.key, e.velocity};
        messages.push_back(m);
    }
    Performance out;
    const double tail =
        static_cast<double>(end_frame - (messages.empty() ? 0 : messages.back().frame)) /
        engine.sample_rate();
    const auto run = run_offline(engine, messages, period, tail,
                                 [&](const Engine& e) { out.status.push_back(e.status()); });
    midi::cue_lead::Reader reader;
    for (const auto& [chords, events] :
         {std::pair{&run.chords, &out.chords}, std::pair{&run.cues, &out.cues}})
        for (const TimedMessage& m : *chords) {
            if (events == &out.cues && reader.read(m.message)) {
                if (const auto r = reader.take_retime())
                    out.retimes.push_back({m.frame, *r});
                continue;
            }
            events->push_back(
                {m.frame, m.message.bytes[0], m.message.bytes[1], m.message.bytes[2]});
        }
    out.reports = run.reports;
    return out;
}

/// Frames of the note-ons that start a stroke (the first note-on at a frame).
inline std::vector<std::int64_t> stroke_frames(const std::vector<TimedEvent>& events) {
    std::vector<std::int64_t> frames;
    for (const TimedEvent& e : events)
        if (e.on() && (frames.empty() || frames.back() != e.frame))
            frames.push_back(e.frame);
    return frames;
}

/// Quarter notes of `pitches` from `start` at `bpm`, each held `legato` of its beat.
inline std::vector<midi::Note> quarter_notes(const std::vector<int>& pitches, double bpm,
                                             double start = 1.0, double legato = 0.9) {
    std::vector<midi::Note> notes;
    const double beat = 60.0 / bpm;
    for (std::size_t i = 0; i < pitches.size(); ++i) {
        midi::Note n;
        n.pitch = static_cast<std::uint8_t>(pitches[i]);
        n.velocity = 90;
        n.on = start + static_cast<double>(i) * beat;
        n.off = n.on + legato * beat;
        notes.push_back(n);
    }
    return notes;
}

} // namespace duet::accompany::test
