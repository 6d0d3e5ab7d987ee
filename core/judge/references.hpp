#pragma once

#include "accompany/harmony_model.hpp"
#include "judge/fit.hpp"
#include "judge/frames.hpp"
#include "music/token.hpp"

#include <array>
#include <span>
#include <string_view>

namespace duet::judge {

/// What the training songs' harmony does: the listening chooser's HMM and the most frequent
/// labelled chord.
struct HarmonyStatistics {
    accompany::HarmonyModel model;
    music::Chord majority = music::Chord::C;
};

/// Learns the statistics from songs (their labelled frames), with add-one smoothing.
HarmonyStatistics learn_harmony(std::span<const data::Song> songs);

/// The references every predictor is judged beside.
enum class Reference {
    annotated,         ///< the data set's chords: the ceiling
    tonic,             ///< always the tonic (C, or Am where the key is minor)
    majority,          ///< always the training songs' most frequent chord
    template_previous, ///< the template on the previous bar (causal, as the paper's timing)
    label_previous,    ///< the previous bar's annotated chord again
    template_same,     ///< the template on the bar itself: sees the bar's future
    hmm,               ///< forward filter: duration-weighted emissions and a chord bigram (causal)
    hmm_smoother,      ///< the same HMM's forward-backward smoother: each sixteenth's likeliest
                       ///< chord given the whole phrase's melody (sees the future)
    repetition,        ///< the template on the bar that followed the latest earlier bar alike to
                       ///< the one just played (the engine's memory, alone; causal)
};
inline constexpr std::array<Reference, 9> kReferences = {Reference::annotated,
                                                         Reference::tonic,
                                                         Reference::majority,
                                                         Reference::template_previous,
                                                         Reference::label_previous,
                                                         Reference::template_same,
                                                         Reference::hmm,
                                                         Reference::hmm_smoother,
                                                         Reference::repetition};
std::string_view name(Reference reference);
/// Whether it may use what the melody plays later than the moment it is scored at.
bool sees_future(Reference reference);

/// The chord each frame of `phrase` hears from `reference` (frames: phrase_frames of it).
FrameChords reference_chords(Reference reference, const data::Song& song, const Phrase& phrase,
                             std::span<const Frame> frames, const HarmonyStatistics& statistics);

/// The plain HMM baseline's frames: at each sixteenth, the chord most probable given the melody
/// up to the sixteenth before (the harmony model's forward filter, each heard sixteenth one
/// emission), with no chord model and no hysteresis.
FrameChords forward_filter(std::span<const Frame> frames, const HarmonyStatistics& statistics);

/// The same HMM seeing the whole phrase: at each sixteenth, the chord most probable given all of
/// the phrase's melody (forward-backward). What the melody alone says of the labels, with the
/// future known: the ceiling of the harmony model, not of a causal accompanist.
FrameChords forward_backward(std::span<const Frame> frames, const HarmonyStatistics& statistics);

} // namespace duet::judge
