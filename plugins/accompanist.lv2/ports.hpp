#pragma once

#include <cstdint>

namespace duet::plugins::accompanist {

/// The accompanist's ports, as numbered by lv2:index in accompanist.ttl.
enum PortIndex : std::uint32_t {
    port_melody_in = 0,   ///< atom:Sequence of MIDI in: the human's melody
    port_chords_out,      ///< atom:Sequence of MIDI out: the chords, when they must sound
    port_cue_out,         ///< atom:Sequence of MIDI out: the same notes, `lead` earlier
    port_tempo,           ///< control in: tempo prior of a new phrase, BPM
    port_beats_per_bar,   ///< control in: meter numerator
    port_lead,            ///< control in: s the cue precedes the chord
    port_anticipate,      ///< control in: toggle, decide `lead` before the bar line
    port_key,             ///< control in: -1 auto, 0..11 major, 12..23 minor keys
    port_model,           ///< control in: models::lstm or models::template_baseline
    port_octave,          ///< control in: MIDI octave of the chord's root
    port_velocity,        ///< control in: 1..127, or 0 to follow the human
    port_channel,         ///< control in: output MIDI channel 1..16
    port_strokes,         ///< control in: 0 the paper's rule, or 1, 2, 4 strokes per bar
    port_phrase_end_bars, ///< control in: bars of silence that end a phrase
    port_tolerance,       ///< control in: tokenizer tolerance, s
    port_release_gap,     ///< control in: s between a release and the next stroke
    port_bar,             ///< control out: the human's current bar, 0 when no phrase runs
    port_tracked_tempo,   ///< control out: tracked tempo, BPM
    port_chord,           ///< control out: chord of the current bar, -1 none
    port_next_chord,      ///< control out: chord planned or guessed for the next bar, -1 none
    port_ck,              ///< control out: strokes (CK) of the current bar
    port_lstm_loaded,     ///< control out: toggle, whether the LSTM model loaded
    port_reset,           ///< control in: trigger, a rise ends the phrase now
    port_listen,          ///< control in: toggle, re-choose each stroke from the bar heard so far
    port_downbeat_window, ///< control in: s the downbeat stroke may wait for the human's note
    port_pickup,          ///< control in: beats before bar 1 (anacrusis), -1 found from the notes
    port_notify,          ///< atom:Sequence out: an accompanist:Bar object per decision
    port_count
};

/// The first and one past the last input control port.
inline constexpr std::uint32_t first_control_input = port_tempo;
inline constexpr std::uint32_t end_control_inputs = port_bar;

} // namespace duet::plugins::accompanist
