#pragma once

#include "accompany/engine.hpp"
#include "accompany/settings.hpp"

namespace duet::plugins::accompanist {

/// The input control ports' raw values, as the host set them. The initial values are the ports'
/// lv2:default values in accompanist.ttl, which give accompany::Settings{}.
struct ControlInputs {
    float tempo = 90.0f;
    float beats_per_bar = 4.0f;
    float lead = 0.0f;
    float anticipate = 0.0f;
    float key = 0.0f;
    float model = 0.0f;
    float octave = 3.0f;
    float velocity = 80.0f;
    float channel = 1.0f; ///< 1..16 as musicians count them
    float strokes = 0.0f;
    float phrase_end_bars = 2.0f;
    float tolerance = 0.03f;
    float release_gap = 0.02f;
    float listen = 1.0f;
    float downbeat_window = 0.0f;
    float pickup = 0.0f;
};

/// The engine settings for these control values, sanitized: integers are rounded, times in
/// seconds taken to the microsecond (0.1f is 0.1 s, not 0.1000000015 s), a value that is not
/// finite takes its default, the channel moves from 1..16 to 0..15, `anticipate` above 0.5
/// selects DecisionMode::anticipate, `model` at or above 0.5 the template baseline, `listen` above
/// 0.5 Harmony::listen (else the paper's Harmony::bar), and a `key` outside -1..23 is automatic.
/// Real-time safe.
accompany::Settings to_settings(const ControlInputs& controls) noexcept;

/// The key control's value for a key setting (keys::auto_key for automatic).
float key_control(const std::optional<music::Key>& key) noexcept;
/// The model control's value for a model choice.
float model_control(accompany::ModelChoice model) noexcept;

/// The output control ports' values.
struct ControlOutputs {
    float bar = 0.0f;
    float tracked_tempo = 0.0f;
    float chord = -1.0f;
    float next_chord = -1.0f;
    float ck = 0.0f;
    float lstm_loaded = 0.0f;
};

/// The outputs for the engine's status. Real-time safe.
ControlOutputs to_outputs(const accompany::Status& status) noexcept;

} // namespace duet::plugins::accompanist
