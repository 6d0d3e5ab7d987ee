#include "judge/score_song.hpp"

#include "data/time_warp.hpp"

#include <cmath>
#include <stdexcept>

namespace duet::judge {

data::Song song_from_score(const score::Score& score, const std::string& name) {
    if (score.beats_per_bar != 4 || score.beat_unit != 4)
        throw std::invalid_argument(name + ": the judge plays 4/4 scores only");
    if (score.chords.empty())
        throw std::invalid_argument(name + ": the score writes no chords (a `chords` line)");
    const double beat = 60.0 / data::kTargetBpm;
    const double written_beat = 60.0 / score.bpm;
    data::Song song;
    song.folder = name;
    for (midi::Note n : score.notes) {
        n.on = n.on / written_beat * beat;
        n.off = n.off / written_beat * beat;
        song.melody.push_back(n);
    }
    const auto bars = static_cast<std::size_t>(std::ceil(score.length_beats / 4.0 - 1e-9));
    for (std::size_t b = 0; b < bars; ++b)
        song.bars.push_back({4.0 * b * beat, 4.0 * (b + 1) * beat, 4});
    for (const score::ChordMark& c : score.chords) {
        data::ChordSegment segment;
        segment.start = c.start * beat;
        segment.end = c.end * beat;
        segment.chord.chord = c.chord;
        segment.chord.reduction =
            c.chord ? data::ChordReduction::triad : data::ChordReduction::no_chord;
        song.chords.push_back(segment);
    }
    song.keys.push_back({0.0, 4.0 * bars * beat, music::Key{}});
    return song;
}

} // namespace duet::judge
