#pragma once

#include "data/song.hpp"
#include "score/score.hpp"

#include <string>

namespace duet::judge {

/// A score with written chords as a song the judge can play and score, prepared as POP909's are:
/// in C as written, stretched to data::kTargetBpm (90 BPM), a bar every `beats_per_bar` beats
/// (4/4 scores only), its chords as the annotation. Throws std::invalid_argument for a score
/// that is not in 4/4 or writes no chords.
data::Song song_from_score(const score::Score& score, const std::string& name);

} // namespace duet::judge
