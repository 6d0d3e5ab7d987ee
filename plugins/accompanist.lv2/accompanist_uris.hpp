#pragma once

// The Duet Accompanist's public vocabulary, for hosts and tests: the plugin's URI, its port
// symbols (the JACK port names under jalv), the values of its enumerated controls, and the
// properties it keeps in LV2 state. Self-contained: no LV2 or Duet header is needed to include it.
//
// State (state:interface), besides the control ports the host saves itself:
//   stateVersion  atom:Int, state_version below
//   model         atom:String, "lstm" or "template": the model choice in effect
//   key           atom:String, "auto" or a key name ("C", "F#", "Ebm" ...): the key in effect
// A restored model or key holds until its control port is moved, so that a host that restores
// only the plugin's state still gets the session's choice back (hosts that also restore the
// ports, as jalv and Carla do, set the same values).

namespace duet::plugins::accompanist {

namespace uris {
inline constexpr const char* plugin = "http://duet-music.org/plugins/accompanist";

inline constexpr const char* stateVersion =
    "http://duet-music.org/plugins/accompanist#stateVersion";
inline constexpr const char* model = "http://duet-music.org/plugins/accompanist#model";
inline constexpr const char* key = "http://duet-music.org/plugins/accompanist#key";

// notify: one accompanist:Bar object per decision, sent in the period the bar's chord is decided,
// at its frame 0, with the properties:
//   number         atom:Long    the phrase's bar the chord is for (2, 3, ...)
//   played         atom:Bool    false: the previous bar was silent, the bar rests
//   chord          atom:Int     the downbeat's chord, in C (chords:: values; -1 resting)
//   probabilities  atom:Vector of atom:Float, the model's seven (chords:: order)
//   strokes        atom:Int     CK
//   tempo          atom:Double  the tracked tempo at the decision, BPM
//   lineOffset     atom:Long    frames from the event to the bar's predicted first beat
//   usedLstm       atom:Bool    the LSTM decided (else the template)
inline constexpr const char* Bar = "http://duet-music.org/plugins/accompanist#Bar";
inline constexpr const char* number = "http://duet-music.org/plugins/accompanist#number";
inline constexpr const char* played = "http://duet-music.org/plugins/accompanist#played";
inline constexpr const char* chord = "http://duet-music.org/plugins/accompanist#chord";
inline constexpr const char* probabilities =
    "http://duet-music.org/plugins/accompanist#probabilities";
inline constexpr const char* strokes = "http://duet-music.org/plugins/accompanist#strokes";
inline constexpr const char* tempo = "http://duet-music.org/plugins/accompanist#tempo";
inline constexpr const char* lineOffset = "http://duet-music.org/plugins/accompanist#lineOffset";
inline constexpr const char* usedLstm = "http://duet-music.org/plugins/accompanist#usedLstm";
} // namespace uris

/// The version of the state properties this build writes.
inline constexpr int state_version = 1;

/// The trained chord model's file name inside the bundle.
inline constexpr const char* model_file = "chord-lstm.duetlstm";

/// Port symbols (stable across versions).
namespace symbols {
inline constexpr const char* melody_in = "melody_in";
inline constexpr const char* chords_out = "chords_out";
inline constexpr const char* cue_out = "cue_out";
inline constexpr const char* tempo = "tempo";
inline constexpr const char* beats_per_bar = "beats_per_bar";
inline constexpr const char* lead = "lead";
inline constexpr const char* anticipate = "anticipate";
inline constexpr const char* key = "key";
inline constexpr const char* model = "model";
inline constexpr const char* octave = "octave";
inline constexpr const char* velocity = "velocity";
inline constexpr const char* channel = "channel";
inline constexpr const char* strokes = "strokes";
inline constexpr const char* phrase_end_bars = "phrase_end_bars";
inline constexpr const char* tolerance = "tolerance";
inline constexpr const char* release_gap = "release_gap";
inline constexpr const char* bar = "bar";
inline constexpr const char* tracked_tempo = "tracked_tempo";
inline constexpr const char* chord = "chord";
inline constexpr const char* next_chord = "next_chord";
inline constexpr const char* ck = "ck";
inline constexpr const char* lstm_loaded = "lstm_loaded";
inline constexpr const char* reset = "reset";
inline constexpr const char* listen = "listen";
inline constexpr const char* downbeat_window = "downbeat_window";
inline constexpr const char* pickup = "pickup";
inline constexpr const char* notify = "notify";
} // namespace symbols

/// Values of the `model` control.
namespace models {
inline constexpr float lstm = 0.0f;
inline constexpr float template_baseline = 1.0f;
} // namespace models

/// Values of the `key` control: auto_key, or the tonic (C = 0 .. B = 11) plus minor_offset for
/// the minor keys.
namespace keys {
inline constexpr float auto_key = -1.0f;
inline constexpr float minor_offset = 12.0f;
} // namespace keys

/// Values of the `chord` and `next_chord` outputs: none, or the class index of Table II
/// (0 C, 1 Dm, 2 Em, 3 F, 4 G, 5 Am, 6 Bdim), in C, the model's key.
namespace chords {
inline constexpr float none = -1.0f;
} // namespace chords

} // namespace duet::plugins::accompanist
