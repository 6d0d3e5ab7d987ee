#pragma once

#include "accompany/bar_memory.hpp"
#include "accompany/chord_chooser.hpp"
#include "accompany/key_estimator.hpp"
#include "accompany/melody_buffer.hpp"
#include "accompany/output_stream.hpp"
#include "accompany/settings.hpp"
#include "accompany/tempo_tracker.hpp"
#include "midi/cue_lead.hpp"
#include "midi/midi_event.hpp"
#include "model/chord_model.hpp"
#include "model/template_chord_model.hpp"
#include "music/token.hpp"
#include "rt/spsc_ring.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace duet::accompany {

/// What the engine decided for one bar, published when the decision is made.
struct BarReport {
    int bar = 0;                        ///< 1-based bar of the phrase this chord is for (2, 3, ...)
    std::int64_t decided = 0;           ///< frame of the decision
    std::int64_t bar_line = 0;          ///< the predicted frame of the bar's first beat
    double bpm = 0.0;                   ///< tracked tempo at the decision
    bool played = false;                ///< false: the previous bar was silent, the bar rests
    music::Chord chord{};               ///< in C (the model's key): the downbeat's chord
    std::array<std::uint8_t, 3> keys{}; ///< the voiced MIDI keys, in the melody's key
    music::Key key{};                   ///< the key used to transpose
    model::ChordProbabilities probabilities{};
    music::BarTokens tokens{}; ///< the previous bar's tokens the decision saw
    int steps_seen = 0;        ///< of those, how many were heard (the rest extrapolated)
    int pitch_variation = 1;   ///< τ of the previous bar
    int strokes = 0;           ///< CK
    std::array<std::int64_t, 4> stroke_frames{}; ///< when each stroke sounds (predicted)
    std::uint8_t velocity = 0;
    bool used_lstm = false;
};

/// The engine's state for the output control ports (read after process()).
struct Status {
    int bar = 0;                       ///< the human's current bar, 1-based; 0 when no phrase runs
    double bpm = 0.0;                  ///< tracked tempo (the prior when no phrase runs)
    std::optional<music::Chord> chord; ///< the chord of the current bar, if one plays (the last
                                       ///< one struck: re-chosen strokes change it)
    std::optional<music::Chord> next_chord; ///< the current best guess for the next bar
    int strokes = 0;                        ///< CK of the current bar
    music::Key key{};                       ///< key in use
    bool lstm_available = false;
};

/// The accompanist: follows the human's melody and schedules the chords (Eq. 12), one
/// implementation for the live plugin and the offline renderer.
///
/// Time runs in sample frames. process() takes one period: the human's MIDI events with frames
/// relative to the period's start, and writes the chord events (`chords`) and the same notes
/// `lead` earlier (`cues`), each at its exact frame. The first note-on of a phrase is beat 1 of
/// bar 1, or `pickup_beats` before it (a partial bar 0, no chord for bar 1 either), or, with the
/// automatic pickup, where the first bars' long notes put the bar lines; the tempo starts at the
/// prior and follows the human (TempoTracker). As each sixteenth step of a bar ends, its token is
/// fed to the chord models (both, so either may be chosen at any time); the next bar's chord is
/// decided at the bar line (DecisionMode::at_bar_line: the cue goes out then and the chord `lead`
/// later) or `lead` before it from the bar so far, the unheard steps holding what sounds
/// (DecisionMode::anticipate: cue `lead` early, chord on the bar line). The bar gets CK strokes,
/// each placed at its step of the tracked beat, committed `lead` before it sounds, and released
/// `release_gap` before the next. With Harmony::listen a ChordChooser hears every sixteenth of the
/// phrase (an HMM forward filter over the chords, the model's probabilities weighing in at each bar
/// line), the downbeat's chord and each stroke's are its choice for the stroke's step when the
/// stroke is committed, and when what has been heard calls for another chord than the one sounding
/// (past the chooser's hysteresis) a corrective stroke is added on the next sixteenth that the lead
/// still allows (at most kMaxCorrections a bar, none on its last sixteenth). It also remembers the
/// session's bars (BarMemory): when the bar just played is like one played before, the chooser
/// expects the bar that followed it then. A downbeat note that has sounded when the downbeat stroke
/// is committed is heard with it; with a downbeat window the downbeat stroke waits up to that long
/// for the human's downbeat note, and its chord then fits it. A bar whose previous bar was silent
/// rests; a silence longer than phrase_end_bars ends the phrase (everything is released) and the
/// next note-on starts a new one. Anticipating, a stroke committed `lead` ahead keeps its chord,
/// but its time is the tracker's to the end: after each of the human's onsets, every stroke cued
/// and not yet sounding whose beat the tracker now puts elsewhere (by a millisecond or more) is
/// retimed on the cue output (midi::cue_lead::Retime), so the arm, which needs the chord a long
/// lead ahead but its time only its stroke's lead and its controller's preview ahead (0.38 s at
/// 125 Hz), strikes on the beat as it is heard.
/// `chords` keeps the committed times.
///
/// Real time: the constructor allocates everything; process(), set_settings() and panic() do not
/// allocate, lock or throw.
class Engine {
public:
    static constexpr std::size_t max_events_per_period = 512;
    /// Corrective strokes a bar may add (Harmony::listen).
    static constexpr int kMaxCorrections = 3;
    /// The last step (0-based) of a bar on which a correction may sound: not the bar's last.
    static constexpr int kLastCorrectionStep = 14;

    /// `lstm` may be null (then the template baseline decides whatever the setting says); it is
    /// borrowed and must outlive the engine. Throws std::invalid_argument for a sample rate that
    /// is not positive and finite.
    Engine(double sample_rate, const Settings& settings, model::ChordModel* lstm);

    /// One period of `frames` frames. `input` holds the human's MIDI events (frames relative to
    /// the period start, in order; anything but note-on/off is ignored). The returned spans stay
    /// valid until the next call.
    void process(std::uint32_t frames, std::span<const midi::MidiEvent> input) noexcept;
    [[nodiscard]] std::span<const midi::MidiEvent> chords() const noexcept;
    [[nodiscard]] std::span<const midi::MidiEvent> cues() const noexcept;

    /// Takes new settings (sanitized). The tempo prior and meter apply from the next phrase; the
    /// rest from the next decision.
    void set_settings(const Settings& settings) noexcept;
    [[nodiscard]] const Settings& settings() const noexcept { return settings_; }

    /// Ends the phrase: in the next period every sounding chord and cue note is released at its
    /// first frame and nothing more is scheduled until the next note-on. Call it on deactivate
    /// and when output must stop.
    void panic() noexcept;

    [[nodiscard]] Status status() const noexcept;
    /// No phrase runs and no event is pending on either output.
    [[nodiscard]] bool idle() const noexcept;
    /// Bar decisions, oldest first, for a consumer thread (UI, offline writer). Overflow drops the
    /// newest and counts it.
    [[nodiscard]] rt::SpscRing<BarReport>& reports() noexcept { return reports_; }
    [[nodiscard]] std::uint64_t reports_dropped() const noexcept { return reports_dropped_; }
    /// Frames processed so far (the start of the next period).
    [[nodiscard]] std::int64_t now() const noexcept { return now_; }
    [[nodiscard]] const TempoTracker& tracker() const noexcept { return tracker_; }
    /// The pickup (beats) the automatic setting found in the phrase, 0 when none.
    [[nodiscard]] double detected_pickup() const noexcept { return detected_pickup_; }
    [[nodiscard]] double sample_rate() const noexcept { return sample_rate_; }

    /// How the listening chooser weighs the model and what it hears (Harmony::listen). It starts
    /// the chooser afresh (what it heard is forgotten), so set it before a performance; not from
    /// the real-time thread while process() runs.
    void set_chooser_tuning(const ChooserTuning& tuning) noexcept {
        chooser_ = ChordChooser(tuning);
    }
    /// Strokes struck with another chord than the one sounding before them, within a bar (re-chosen
    /// strokes and corrections), and corrective strokes added, since construction.
    [[nodiscard]] std::uint64_t chords_rechosen() const noexcept { return rechosen_; }
    [[nodiscard]] std::uint64_t corrections() const noexcept { return corrections_total_; }
    /// Retimes written on the cue output, and those left out for want of room, since construction.
    [[nodiscard]] std::uint64_t retimes() const noexcept { return retimes_sent_; }
    [[nodiscard]] std::uint64_t retimes_dropped() const noexcept { return retimes_dropped_; }
    /// A cued stroke is retimed when the tracker moves its beat by at least this much (s).
    static constexpr double kRetimeStep = 0.001;

private:
    struct PlannedStroke {
        double beats = 0.0;   ///< score position
        double bar_end = 0.0; ///< score position of its bar's end
        int step = 0;         ///< 0..15 within its bar
        bool correction = false;
        bool committed = false;
    };
    static constexpr std::size_t kMaxStrokes = 4 + kMaxCorrections;
    /// A stroke on the cue output not yet sounding, as the cue's reader expects it.
    struct CuedStroke {
        double beats = 0.0;    ///< score position
        double promised = 0.0; ///< s: when the cue stream says it sounds
        std::uint8_t channel = 0;
    };
    static constexpr std::size_t kMaxCued = 16;
    struct PendingRetime {
        std::int64_t frame = 0;
        std::uint8_t channel = 0;
        midi::cue_lead::Retime retime;
        double beats = 0.0;    ///< the stroke's score position
        double promised = 0.0; ///< its time before the retime, s
    };
    static constexpr std::size_t kMaxRetimesPerPeriod = 32;

    static constexpr double kNoTime = 1.0e300;
    double seconds(std::int64_t frame) const noexcept { return frame / sample_rate_; }
    std::int64_t frame_at(double time) const noexcept;
    double step_beats() const noexcept { return phrase_bpb_ / double(music::kStepsPerBar); }
    double bar_start_beats(int bar) const noexcept { return (bar - 1) * double(phrase_bpb_); }
    /// The model that decides: the LSTM when chosen and loaded, else the template.
    model::ChordModel& active_model() noexcept;
    const model::ChordModel& active_model() const noexcept;

    void handle(const midi::MidiEvent& event, std::int64_t frame) noexcept;
    void start_phrase(double time) noexcept;
    /// Automatic pickup: moves the bar clock when the first bars' long notes clearly fall on
    /// other beats than its bar lines.
    void detect_pickup(double now) noexcept;
    void end_phrase(std::int64_t frame) noexcept;
    /// Runs every step boundary, decision and stroke commit due at or before `frame`, in order.
    void advance_to(std::int64_t frame) noexcept;
    /// The human's bar `bar` as tokens, open notes closed at `close_at`.
    music::BarTokens tokens_of(int bar, double close_at) noexcept;
    void finish_step(double time) noexcept;
    void decide(std::int64_t frame) noexcept;
    void commit_stroke(std::size_t index, std::int64_t frame) noexcept;
    /// The chord stroke `index` strikes if committed now (Harmony::listen re-chooses it).
    music::Chord stroke_chord(std::size_t index) const noexcept;
    /// The human's downbeat note for the bar whose line is at `line` s, if it came already.
    void find_downbeat_note(double line) noexcept;
    /// After an onset at `frame`: retimes the cued strokes whose beat the tracker has moved.
    void retime_cued(std::int64_t frame) noexcept;
    /// Puts this period's retimes among its cue events (cue_out_, frames from `start`).
    void merge_retimes(std::int64_t start) noexcept;
    /// After a heard step: adds a corrective stroke when the chooser calls for another chord.
    void consider_correction(double now) noexcept;
    /// The chord the human hears now, if any.
    std::optional<music::Chord> sounding() const noexcept {
        return holding_ ? held_chord_ : std::optional<music::Chord>{};
    }
    void start_next_bar() noexcept;
    double next_step_time() const noexcept;
    double decision_time() const noexcept;
    double stroke_commit_time(std::size_t index) const noexcept;

    double sample_rate_;
    Settings settings_;
    model::ChordModel* lstm_;
    model::TemplateChordModel template_;

    TempoTracker tracker_;
    MelodyBuffer melody_;
    KeyEstimator key_estimator_;
    OutputStream chord_stream_, cue_stream_;
    std::array<midi::MidiEvent, max_events_per_period> chord_out_{}, cue_out_{}, cue_scratch_{};
    std::size_t chord_count_ = 0, cue_count_ = 0;
    std::array<midi::Note, MelodyBuffer::capacity> scratch_{};
    rt::SpscRing<BarReport> reports_;
    std::uint64_t reports_dropped_ = 0;

    std::int64_t now_ = 0;
    bool panic_ = false;
    // The phrase.
    bool running_ = false;
    int phrase_bpb_ = 4;
    std::int64_t cursor_ = 0;      ///< the frame being processed
    double last_activity_ = 0.0;   ///< last onset or release, s
    double last_onset_ = 0.0;      ///< s
    int bar_ = 0;                  ///< the human's bar being tokenized, 1-based (0: a pickup)
    int first_bar_ = 1;            ///< the phrase's first bar: 0 with a pickup set, else 1
    double phrase_start_ = 0.0;    ///< the phrase's first onset, s
    bool pickup_pending_ = false;  ///< the automatic pickup is still to be looked for
    double detected_pickup_ = 0.0; ///< beats the automatic pickup moved the bar clock by
    int steps_done_ = 0;           ///< tokens of bar_ pushed to the models
    music::BarTokens pushed_{};
    bool decided_ = false;                      ///< the decision for bar_ + 1 is made
    double decided_at_ = 0.0;                   ///< when it was made, s
    music::Key key_{};                          ///< key of the bar being tokenized
    std::optional<music::Chord> current_chord_; ///< chord of bar_ (what sounds now)
    std::optional<music::Chord> last_played_;   ///< the last chord played in the phrase
    int current_strokes_ = 0;
    // The next bar's plan.
    BarReport next_{};
    std::array<PlannedStroke, kMaxStrokes> strokes_{};
    int stroke_count_ = 0;
    int strokes_bar_ = 0; ///< the bar the planned strokes belong to
    int bar_corrections_ = 0;
    // Listening (Harmony::listen): the bar being played, heard so far.
    ChordChooser chooser_;
    BarMemory memory_;                 ///< the session's bars, across phrases
    music::BarTokens heard_tokens_{};  ///< the bar being played, as heard
    double downbeat_onset_ = -kNoTime; ///< the human's downbeat note-on for stroke 0, s
    music::Token downbeat_token_ = music::kRest;
    std::optional<music::Chord> held_chord_;
    /// The chord struck on a bar's downbeat, for the bar memory (by bar parity: with a lead the
    /// next bar's comes before this one ends).
    struct DownbeatChord {
        int bar = -1;
        music::Chord chord{};
    };
    std::array<DownbeatChord, 2> downbeats_{};
    std::uint64_t rechosen_ = 0, corrections_total_ = 0;
    // Strokes cued ahead and not yet sounding, and this period's retimes of them.
    std::array<CuedStroke, kMaxCued> cued_{};
    std::size_t cued_count_ = 0;
    std::array<PendingRetime, kMaxRetimesPerPeriod> pending_retimes_{};
    std::size_t pending_retime_count_ = 0;
    std::uint64_t retimes_sent_ = 0, retimes_dropped_ = 0;
    // The last committed stroke, released before the next.
    std::array<std::uint8_t, 3> held_keys_{};
    bool holding_ = false;
    std::uint8_t held_channel_ = 0;
    std::int64_t held_sound_ = 0; ///< the frame it sounds at
};

} // namespace duet::accompany
