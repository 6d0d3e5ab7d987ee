#include "accompany/settings.hpp"

#include <algorithm>
#include <cmath>

namespace duet::accompany {

namespace {

double finite_in(double value, double fallback, double low, double high) noexcept {
    return std::isfinite(value) ? std::clamp(value, low, high) : fallback;
}

int nearest_stroke_count(int strokes) noexcept {
    if (strokes <= 0)
        return 0;
    if (strokes <= 1)
        return 1;
    if (strokes <= 2)
        return 2;
    return 4;
}

} // namespace

Settings sanitized(const Settings& s) noexcept {
    const Settings d;
    Settings out = s;
    out.tempo_bpm = finite_in(s.tempo_bpm, d.tempo_bpm, 30.0, 300.0);
    out.beats_per_bar = std::clamp(s.beats_per_bar, 1, 12);
    out.lead = finite_in(s.lead, d.lead, 0.0, 2.0);
    if (s.decision != DecisionMode::at_bar_line && s.decision != DecisionMode::anticipate)
        out.decision = d.decision;
    if (s.key && (s.key->tonic < 0 || s.key->tonic > 11))
        out.key.reset();
    if (s.model != ModelChoice::lstm && s.model != ModelChoice::template_baseline)
        out.model = d.model;
    out.octave = std::clamp(s.octave, 1, 7);
    out.velocity = std::clamp(s.velocity, 0, 127);
    out.channel = std::clamp(s.channel, 0, 15);
    out.strokes = nearest_stroke_count(s.strokes);
    out.phrase_end_bars = finite_in(s.phrase_end_bars, d.phrase_end_bars, 0.5, 16.0);
    out.tolerance = finite_in(s.tolerance, d.tolerance, 0.0, 0.2);
    out.release_gap = finite_in(s.release_gap, d.release_gap, 0.0, 0.2);
    if (s.harmony != Harmony::bar && s.harmony != Harmony::listen)
        out.harmony = d.harmony;
    out.downbeat_window = finite_in(s.downbeat_window, d.downbeat_window, 0.0, 0.04);
    if (!std::isfinite(s.pickup_beats))
        out.pickup_beats = d.pickup_beats;
    else if (s.pickup_beats < 0.0)
        out.pickup_beats = -1.0;
    else
        out.pickup_beats =
            std::round(2.0 * std::min(s.pickup_beats, out.beats_per_bar - 0.5)) / 2.0;
    return out;
}

int key_code(const std::optional<music::Key>& key) noexcept {
    if (!key || key->tonic < 0 || key->tonic > 11)
        return -1;
    return key->tonic + (key->minor ? 12 : 0);
}

std::optional<music::Key> key_from_code(int code) noexcept {
    if (code < 0 || code > 23)
        return std::nullopt;
    return music::Key{code % 12, code >= 12};
}

std::string_view name(ModelChoice model) noexcept {
    return model == ModelChoice::lstm ? "lstm" : "template";
}

std::string_view name(DecisionMode mode) noexcept {
    return mode == DecisionMode::anticipate ? "anticipate" : "bar-line";
}

std::string_view name(Harmony harmony) noexcept {
    return harmony == Harmony::listen ? "listen" : "bar";
}

} // namespace duet::accompany
