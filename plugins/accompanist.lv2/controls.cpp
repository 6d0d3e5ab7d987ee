#include "controls.hpp"

#include "accompanist_uris.hpp"

#include <algorithm>
#include <cmath>

namespace duet::plugins::accompanist {

namespace {

/// Rounded to the nearest integer; a value that is not finite gives `fallback`. Values far out of
/// every range are clamped first, so the conversion to int is always defined.
int integer_or(float value, int fallback) noexcept {
    if (!std::isfinite(value))
        return fallback;
    return static_cast<int>(std::lround(std::clamp(value, -1.0e6f, 1.0e6f)));
}

/// A time control in seconds, taken to the microsecond: float controls cannot hold 0.1 exactly,
/// and 0.1f would otherwise schedule a cue 0.1000000015 s early. Non-finite values pass through
/// (sanitized() replaces them).
double seconds(float value) noexcept {
    return std::round(static_cast<double>(value) * 1.0e6) / 1.0e6;
}

float chord_code(const std::optional<music::Chord>& chord) noexcept {
    return chord ? static_cast<float>(music::index(*chord)) : chords::none;
}

} // namespace

accompany::Settings to_settings(const ControlInputs& c) noexcept {
    const accompany::Settings defaults;
    accompany::Settings s;
    s.tempo_bpm = static_cast<double>(c.tempo);
    s.beats_per_bar = integer_or(c.beats_per_bar, defaults.beats_per_bar);
    s.lead = seconds(c.lead);
    s.decision = c.anticipate > 0.5f ? accompany::DecisionMode::anticipate
                                     : accompany::DecisionMode::at_bar_line;
    s.key = accompany::key_from_code(integer_or(c.key, accompany::key_code(defaults.key)));
    s.model =
        c.model >= 0.5f ? accompany::ModelChoice::template_baseline : accompany::ModelChoice::lstm;
    s.octave = integer_or(c.octave, defaults.octave);
    s.velocity = integer_or(c.velocity, defaults.velocity);
    s.channel = integer_or(c.channel, defaults.channel + 1) - 1;
    s.strokes = integer_or(c.strokes, defaults.strokes);
    s.phrase_end_bars = static_cast<double>(c.phrase_end_bars);
    s.tolerance = seconds(c.tolerance);
    s.release_gap = seconds(c.release_gap);
    s.harmony = c.listen > 0.5f ? accompany::Harmony::listen : accompany::Harmony::bar;
    s.downbeat_window = seconds(c.downbeat_window);
    s.pickup_beats = static_cast<double>(c.pickup);
    return accompany::sanitized(s);
}

float key_control(const std::optional<music::Key>& key) noexcept {
    return static_cast<float>(accompany::key_code(key));
}

float model_control(accompany::ModelChoice model) noexcept {
    return model == accompany::ModelChoice::template_baseline ? models::template_baseline
                                                              : models::lstm;
}

ControlOutputs to_outputs(const accompany::Status& status) noexcept {
    ControlOutputs out;
    out.bar = static_cast<float>(status.bar);
    out.tracked_tempo = static_cast<float>(status.bpm);
    out.chord = chord_code(status.chord);
    out.next_chord = chord_code(status.next_chord);
    out.ck = static_cast<float>(status.strokes);
    out.lstm_loaded = status.lstm_available ? 1.0f : 0.0f;
    return out;
}

} // namespace duet::plugins::accompanist
