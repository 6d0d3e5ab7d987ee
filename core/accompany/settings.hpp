#pragma once

#include "music/key.hpp"

#include <optional>
#include <string_view>

namespace duet::accompany {

/// Which chord model decides the bars.
enum class ModelChoice { lstm, template_baseline };

/// When the next bar's chord is chosen.
enum class DecisionMode {
    at_bar_line, ///< the paper: at the bar line, from the whole bar (cues late by `lead`)
    anticipate,  ///< `lead` before the bar line, from the bar so far (cues on time)
};

/// What chord each stroke of a bar strikes.
enum class Harmony {
    bar,    ///< the paper: the chord decided for the bar, on every stroke
    listen, ///< each stroke re-chosen from the bar heard so far, a clash corrected by a re-strike
};

/// Everything a musician sets on the accompanist. Out-of-range or non-finite values are brought
/// into range by sanitized(); the ranges below are the control ports' ranges.
struct Settings {
    double tempo_bpm = 90.0; ///< tempo prior for a new phrase, 30..300
    int beats_per_bar = 4;   ///< meter numerator, 1..12 (16 tokens per bar whatever it is)
    double lead = 0.0;       ///< s the cue precedes the chord, 0..2 (the robot's required lead)
    DecisionMode decision = DecisionMode::at_bar_line;
    std::optional<music::Key> key = music::Key{}; ///< the melody's key; none: estimated as played
    ModelChoice model = ModelChoice::lstm;
    int octave = 3;             ///< MIDI octave of the chord's root, 1..7 (C3 = 48)
    int velocity = 80;          ///< 1..127, or 0: follow the human's mean velocity of the bar
    int channel = 0;            ///< output MIDI channel, 0..15
    int strokes = 0;            ///< strokes per bar: 0 the paper's rule D(τ) (Eq. 13), or 1, 2, 4
    double phrase_end_bars = 2; ///< a silence this long (bars) ends the phrase, 0.5..16
    double tolerance = 0.03;    ///< δ_melody, s (clamped below half a step at the tempo)
    double release_gap = 0.02;  ///< s between a stroke's release and the next stroke, 0..0.2
    Harmony harmony = Harmony::listen;
    /// s the downbeat stroke may wait for the human's downbeat note before its chord is chosen,
    /// 0..0.04 (listen only): the chord then fits that note, and sounds up to this much late.
    double downbeat_window = 0.0;
    /// Beats the first note-on of a phrase comes before bar 1's downbeat (a pickup, anacrusis),
    /// 0..beats_per_bar - 0.5 in half beats; the pickup is a partial bar 0 and bar 2 still has
    /// the first chord. Negative: automatic, found from the first two bars' long notes (see
    /// docs/accompanist.md), 0 when they do not say clearly.
    double pickup_beats = 0.0;

    friend bool operator==(const Settings&, const Settings&) = default;
};

/// `s` with every value in its range: NaN or infinite values take the default, numbers are
/// clamped, `strokes` other than 0, 1, 2, 4 becomes the nearest of those, a negative pickup
/// becomes -1 (automatic) and another is rounded to half beats.
Settings sanitized(const Settings& s) noexcept;

/// Key setting as one integer, as the plugin's control port carries it: -1 automatic, 0..11 the
/// major keys by tonic (C = 0), 12..23 the minor keys by tonic. Out-of-range values are automatic.
int key_code(const std::optional<music::Key>& key) noexcept;
std::optional<music::Key> key_from_code(int code) noexcept;

std::string_view name(ModelChoice model) noexcept;
std::string_view name(DecisionMode mode) noexcept;
std::string_view name(Harmony harmony) noexcept;

} // namespace duet::accompany
