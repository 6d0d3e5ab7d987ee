#pragma once

#include "accompany/chord_chooser.hpp"
#include "accompany/settings.hpp"
#include "judge/fit.hpp"
#include "judge/frames.hpp"
#include "model/chord_model.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace duet::judge {

/// How a phrase is played through the accompaniment engine.
struct RenderSettings {
    accompany::Settings accompanist; ///< as the session sets the plugin
    accompany::ChooserTuning tuning; ///< the listening chooser's
    double sample_rate = 48000.0;
    std::uint32_t period = 64; ///< frames, as a JACK period
};

/// What the engine played over one phrase.
struct PhraseRender {
    FrameChords chords;                ///< the set sounding at each frame (chords_out)
    std::vector<double> downbeat_gaps; ///< per bar after the first with a stroke near its
                                       ///< downbeat: that stroke's onset - the downbeat, s
    std::size_t strokes = 0;           ///< chord onsets
    std::size_t corrections = 0;       ///< corrective strokes added
};

/// Plays the song's phrases in order into one accompany::Engine, as a pianist plays the song
/// through at a rehearsal (the engine remembers the song's bars from phrase to phrase): each
/// phrase's melody (phrase_melody) starts half a second after the engine has gone quiet from the
/// one before, and is fed period by period through the offline runner as a JACK host would. What
/// sounds at each frame is read from the chords the engine wrote. `lstm` may be null (the
/// engine's template then decides); the engine resets it at each phrase. `frames` holds the
/// phrase_frames of each phrase.
std::vector<PhraseRender> render_song(const data::Song& song, std::span<const Phrase> phrases,
                                      std::span<const std::vector<Frame>> frames,
                                      model::ChordModel* lstm, const RenderSettings& settings);

} // namespace duet::judge
