#pragma once

#include "accompanist.lv2/bar_report_reader.hpp"
#include "engine/rehearsal.hpp"
#include "jack/midi_recorder.hpp"
#include "meter.lv2/bar_message_reader.hpp"
#include "midi/note.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace duet::engine {

/// A take as recorded: both voices in seconds from the player's start, and the meter's readings
/// at the end.
struct RecordedTake {
    std::vector<midi::Note> melody;
    /// The partner, as the human heard it and the meter measured it: the accompanist's chords,
    /// the arm's struck keys, or the piano's (ArmLink).
    std::vector<midi::Note> chords;
    std::string partner_source; ///< the port recorded as the partner ("client:port")
    std::string partner;        ///< what it is ("the chords", "the arm's keys", "the piano")
    std::map<std::string, float> meter;       ///< the meter's output controls, by symbol
    std::map<std::string, float> accompanist; ///< the accompanist's output controls
    /// The accompanist's input controls at the end: the settings it played with (its lead and
    /// anticipation as the arm's link set them, key, model, strokes ...), by symbol.
    std::map<std::string, float> accompanist_controls;
    /// The robot's output controls at the end, when one played (its lead, its strokes late,
    /// its retimes and those that came too late ...), by symbol.
    std::map<std::string, float> robot;
    double sample_rate = 48000.0;
    /// The JACK frame the take's times count from (a frame time: it wraps at 2^32).
    jack_nframes_t start_frame = 0;
    double bpm = 90.0;
    int beats_per_bar = 4;
    std::string melody_source;
    std::filesystem::path soundfont; ///< the synth's, for the WAV; empty: no WAV
    std::size_t events_lost = 0;     ///< recorder overflows and rejected events
    /// Notes of either voice the recorders saw start and never saw end (a note that starts and
    /// ends in one frame has ended).
    std::size_t still_sounding = 0;
    /// The meter's per-bar messages (meter:Bar), the latest of each bar, in bar order; empty
    /// when the host did not hear them.
    std::vector<plugins::meter::BarMessage> meter_bars;
    /// The accompanist's decisions (accompanist:Bar), in the order made, frames from the take's
    /// start; empty when the host did not hear them.
    std::vector<plugins::accompanist::BarDecision> accompanist_bars;
};

/// Records a take of a rehearsal: two MidiRecorders, opened as helper clients that capture()
/// leaves out. The human's is connected to whatever feeds the accompanist's melody_in (the
/// built-in player, a keyboard, both) and follows that as it is repatched (poll()); the
/// partner's to what the human hears and the meter measures (Rehearsal::arm_link(): chords_out,
/// the arm's keys_out, or the piano's MIDI out), following it as the arm changes.
class TakeRecorder {
public:
    /// Opens the recorders and connects them; throws std::logic_error when the rehearsal has no
    /// accompanist, jack::JackError when JACK refuses.
    explicit TakeRecorder(Rehearsal& rehearsal);
    ~TakeRecorder();
    TakeRecorder(const TakeRecorder&) = delete;
    TakeRecorder& operator=(const TakeRecorder&) = delete;

    /// Whether the server's graph has both recorders connected as they should be (every source
    /// of melody_in to the human's, chords_out to the partner's).
    bool connected() const;
    /// Follows the sources of melody_in and drains what was recorded since the last call (keeps
    /// it), for a caller that polls.
    void poll();
    /// Forgets what was recorded so far (a new take).
    void clear();
    /// Chord MIDI events recorded so far (note-ons and note-offs).
    std::size_t chord_events() const { return chord_events_.size(); }
    /// The ports the human's recorder listens to, as last followed.
    const std::vector<std::string>& melody_sources() const { return melody_sources_; }

    /// The take so far, timed from `start` (a frame time: the player's start frame, or when the
    /// recording began).
    RecordedTake take(jack_nframes_t start);
    /// Both voices recorded so far as notes in seconds from `start` (a note still sounding has
    /// off == on), without the rest of take().
    void notes(jack_nframes_t start, std::vector<midi::Note>& human,
               std::vector<midi::Note>& partner);
    /// Forgets the events recorded before frame time `frame`.
    void forget_before(jack_nframes_t frame);
    /// The current frame time, to start a take from, and the server's sample rate.
    jack_nframes_t now() { return chords_.client().frame_time(); }
    /// The two recorders' process callbacks (Rehearsal::process_timings for the rest).
    std::vector<std::pair<std::string, jack::ProcessTiming>> process_timings() const;
    double sample_rate() { return chords_.client().sample_rate(); }

private:
    void follow_sources();

    Rehearsal& rehearsal_;
    jack::MidiRecorder melody_;
    jack::MidiRecorder chords_;
    std::string melody_in_, chords_source_;
    std::vector<std::string> melody_sources_;
    std::vector<jack::MidiEvent> melody_events_, chord_events_;
};

/// MIDI events at absolute frames (wrapping at 2^32, as JACK's) as notes in seconds from frame
/// `start`; a note still sounding at the end has off == on.
std::vector<midi::Note> notes_from(const std::vector<midi::MidiEvent>& events, jack_nframes_t start,
                                   double rate);
/// Notes switched on and not (yet) off in `events`, by channel and key (a note that starts and
/// ends in one frame has ended).
std::size_t sounding_at_end(const std::vector<midi::MidiEvent>& events);

/// Where write_take put the files.
struct TakeFiles {
    std::filesystem::path midi; ///< take.mid: tracks "Melody" and "Accompaniment"
    std::filesystem::path json; ///< take.json: the notes' counts, the chord strokes, the analysis
                                ///< of the recorded MIDI, the meter's readings and its per-bar
                                ///< messages (meter_bars, as the meter sent them; empty when the
                                ///< host did not hear them) and the accompanist's decisions
                                ///< (accompanist_bars) and settings (accompanist_controls)
    std::filesystem::path wav;  ///< take.wav: both tracks through the synth; empty when the take
                                ///< has no soundfont
};

/// Writes take.mid, take.json and (with a soundfont) take.wav, rendered offline at the take's
/// sample rate, into `dir` (created when missing). The analysis uses the same
/// metrics as `duet-cli analyze` on a grid at the melody's written tempo, anchored on the first
/// human keystroke. Throws std::runtime_error naming a file that cannot be written.
TakeFiles write_take(const RecordedTake& take, const std::filesystem::path& dir);

} // namespace duet::engine
