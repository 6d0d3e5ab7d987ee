#pragma once

#include "data/song.hpp"
#include "music/chord.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace duet::judge {

/// A stretch of a song that a pianist would play as one phrase into the accompanist: consecutive
/// regular (4-beat) bars, from a downbeat that carries a melody onset up to the last bar with
/// melody before a silence of two bars or more, or an irregular bar. Bars [first, end) of
/// Song::bars.
struct Phrase {
    std::size_t first = 0;
    std::size_t end = 0;
    [[nodiscard]] std::size_t bars() const { return end - first; }
};

/// How a song is cut into phrases.
struct PhraseOptions {
    /// A melody onset this close to a downbeat (s) counts as on it.
    double tolerance = 0.03;
    /// A silence of this many whole bars ends a phrase (the accompanist's phrase end).
    std::size_t silent_bars = 2;
    /// Shorter phrases are left out: the first bar of a phrase has no chord.
    std::size_t min_bars = 2;
};

/// The phrases of `song`, in order.
std::vector<Phrase> phrases(const data::Song& song, const PhraseOptions& options = {});

/// The melody notes a pianist plays for `phrase`: those with an onset from `tolerance` before its
/// first downbeat to its end, released at the latest at its end.
std::vector<midi::Note> phrase_melody(const data::Song& song, const Phrase& phrase,
                                      double tolerance = 0.03);

/// One sixteenth of a scored bar.
struct Frame {
    double time = 0.0;         ///< the sixteenth's midpoint, stretched s
    std::size_t bar = 0;       ///< index into Song::bars
    int step = 0;              ///< 0..15
    int pitch_class = -1;      ///< the melody's (music::tokenize_bar), -1 for a rest
    int next_pitch_class = -1; ///< the next different melody pitch class later in the bar, or -1
    std::optional<music::Chord> label; ///< the annotated chord sounding then (vocabulary only)
    bool minor = false; ///< the key at that moment is minor (its tonic is A after the move)
};

/// The annotated vocabulary chord sounding at `time` (stretched s), if any.
std::optional<music::Chord> annotated_chord_at(const data::Song& song, double time);

/// Every sixteenth of the phrase's bars after its first (the first has no chord), in order.
std::vector<Frame> phrase_frames(const data::Song& song, const Phrase& phrase);

} // namespace duet::judge
