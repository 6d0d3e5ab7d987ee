#include "judge/frames.hpp"

#include "data/melody_window.hpp"
#include "music/token.hpp"

#include <algorithm>

namespace duet::judge {

namespace {

/// Whether a melody note starts within `tolerance` of `time`.
bool onset_near(const std::vector<midi::Note>& melody, double time, double tolerance) {
    const auto it = std::lower_bound(melody.begin(), melody.end(), time - tolerance,
                                     [](const midi::Note& n, double t) { return n.on < t; });
    return it != melody.end() && it->on <= time + tolerance;
}

/// Whether any melody note starts in [from, to).
bool onset_within(const std::vector<midi::Note>& melody, double from, double to) {
    const auto it = std::lower_bound(melody.begin(), melody.end(), from,
                                     [](const midi::Note& n, double t) { return n.on < t; });
    return it != melody.end() && it->on < to;
}

bool minor_at(const data::Song& song, double time) {
    for (const data::KeySegment& k : song.keys)
        if (time >= k.start && time < k.end)
            return k.key.minor;
    return !song.keys.empty() && song.keys.back().key.minor && time >= song.keys.back().end;
}

} // namespace

std::optional<music::Chord> annotated_chord_at(const data::Song& song, double time) {
    const auto it =
        std::upper_bound(song.chords.begin(), song.chords.end(), time,
                         [](double t, const data::ChordSegment& c) { return t < c.start; });
    if (it == song.chords.begin())
        return std::nullopt;
    const data::ChordSegment& c = *std::prev(it);
    return time < c.end ? c.chord.chord : std::nullopt;
}

std::vector<Phrase> phrases(const data::Song& song, const PhraseOptions& options) {
    std::vector<Phrase> out;
    const std::size_t n = song.bars.size();
    std::size_t bar = 0;
    while (bar < n) {
        // A phrase starts on a regular bar whose downbeat carries an onset.
        if (!song.bars[bar].regular() ||
            !onset_near(song.melody, song.bars[bar].start, options.tolerance)) {
            ++bar;
            continue;
        }
        Phrase p{bar, bar + 1};
        std::size_t silent = 0;
        std::size_t next = bar + 1;
        for (; next < n && song.bars[next].regular(); ++next) {
            if (onset_within(song.melody, song.bars[next].start - options.tolerance,
                             song.bars[next].end - options.tolerance)) {
                silent = 0;
                p.end = next + 1;
            } else if (++silent >= options.silent_bars) {
                break;
            }
        }
        if (p.bars() >= options.min_bars)
            out.push_back(p);
        bar = std::max(next, p.end);
    }
    return out;
}

std::vector<midi::Note> phrase_melody(const data::Song& song, const Phrase& phrase,
                                      double tolerance) {
    const double start = song.bars[phrase.first].start - tolerance;
    const double end = song.bars[phrase.end - 1].end;
    std::vector<midi::Note> notes;
    for (const midi::Note& n : song.melody) {
        if (n.on < start || n.on >= end - tolerance)
            continue;
        midi::Note kept = n;
        kept.off = std::min(kept.off, end);
        notes.push_back(kept);
    }
    return notes;
}

std::vector<Frame> phrase_frames(const data::Song& song, const Phrase& phrase) {
    std::vector<Frame> frames;
    const data::MelodyWindow window(song.melody);
    for (std::size_t bar = phrase.first + 1; bar < phrase.end; ++bar) {
        const data::Bar& b = song.bars[bar];
        const music::BarTokens tokens = window.tokens(b.start);
        const double step = (b.end - b.start) / music::kStepsPerBar;
        for (int s = 0; s < music::kStepsPerBar; ++s) {
            Frame f;
            f.time = b.start + (s + 0.5) * step;
            f.bar = bar;
            f.step = s;
            const music::Token t = tokens[static_cast<std::size_t>(s)];
            f.pitch_class = t == music::kRest ? -1 : music::pitch_class(t);
            for (int later = s + 1; later < music::kStepsPerBar && f.pitch_class >= 0; ++later) {
                const music::Token u = tokens[static_cast<std::size_t>(later)];
                if (u != music::kRest && music::pitch_class(u) != f.pitch_class) {
                    f.next_pitch_class = music::pitch_class(u);
                    break;
                }
            }
            f.label = annotated_chord_at(song, f.time);
            f.minor = minor_at(song, f.time);
            frames.push_back(f);
        }
    }
    return frames;
}

} // namespace duet::judge
