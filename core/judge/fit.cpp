#include "judge/fit.hpp"

#include "music/chord.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace duet::judge {

namespace {

/// The chord class whose set is exactly `mask`, or kChordCount for any other set.
std::size_t histogram_slot(unsigned mask) {
    for (const music::Chord c : music::kAllChords)
        if (music::pitch_class_mask(c) == mask)
            return static_cast<std::size_t>(music::index(c));
    return music::kChordCount;
}

int pitch_class_distance(int a, int b) {
    const int d = std::abs(a - b) % 12;
    return std::min(d, 12 - d);
}

} // namespace

SoundingChords::SoundingChords(std::span<const midi::Note> notes) {
    struct Edge {
        double time;
        int pitch_class;
        int delta;
    };
    std::vector<Edge> edges;
    edges.reserve(notes.size() * 2);
    for (const midi::Note& n : notes) {
        if (!(n.off > n.on))
            continue;
        edges.push_back({n.on, n.pitch % 12, +1});
        edges.push_back({n.off, n.pitch % 12, -1});
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
        return a.time != b.time ? a.time < b.time : a.delta < b.delta;
    });
    std::array<int, 12> count{};
    for (std::size_t i = 0; i < edges.size();) {
        const double t = edges[i].time;
        for (; i < edges.size() && edges[i].time == t; ++i)
            count[static_cast<std::size_t>(edges[i].pitch_class)] += edges[i].delta;
        unsigned mask = 0;
        for (std::size_t pc = 0; pc < 12; ++pc)
            if (count[pc] > 0)
                mask |= 1U << pc;
        if (!masks_.empty() && masks_.back() == mask)
            continue;
        starts_.push_back(t);
        masks_.push_back(mask);
    }
}

unsigned SoundingChords::at(double time) const {
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), time);
    if (it == starts_.begin())
        return 0;
    return masks_[static_cast<std::size_t>(std::prev(it) - starts_.begin())];
}

unsigned mask_of(std::optional<music::Chord> chord) {
    return chord ? music::pitch_class_mask(*chord) : 0U;
}

void score(std::span<const Frame> frames, std::span<const unsigned> chords, FitTally& tally) {
    if (frames.size() != chords.size())
        throw std::invalid_argument("judge::score: one chord per frame");
    unsigned last = 0;
    std::size_t last_bar = 0;
    bool in_run = false;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const Frame& f = frames[i];
        const unsigned mask = chords[i] & 0xFFFU;
        if (!in_run || f.bar != last_bar) {
            if (in_run && f.bar != last_bar + 1)
                last = 0; // a new phrase: its first chord is no change
            ++tally.bars;
            last_bar = f.bar;
            in_run = true;
        }
        if (mask != 0) {
            if (last != 0 && mask != last)
                ++tally.changes;
            last = mask;
            ++tally.histogram[histogram_slot(mask)];
        }
        if (f.pitch_class < 0)
            continue;
        if (mask == 0) {
            ++tally.unaccompanied;
            continue;
        }
        ++tally.melody;
        const bool tone = (mask >> f.pitch_class) & 1U;
        if (tone) {
            ++tally.chord_tone;
        } else if (f.next_pitch_class >= 0 && ((mask >> f.next_pitch_class) & 1U) &&
                   pitch_class_distance(f.pitch_class, f.next_pitch_class) <= 2) {
            ++tally.passing;
        }
        if (f.label) {
            ++tally.labelled;
            if (mask == music::pitch_class_mask(*f.label))
                ++tally.strict;
        }
        for (int pc = 0; pc < 12; ++pc)
            if ((mask >> pc) & 1U) {
                tally.consonance += music::consonance(f.pitch_class, pc);
                ++tally.pairs;
            }
    }
}

Fit fit_of(const FitTally& t) {
    Fit f;
    const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
    f.note_in_chord = ratio(double(t.chord_tone), double(t.melody));
    f.strict = ratio(double(t.strict), double(t.labelled));
    f.ctnctr = ratio(double(t.chord_tone + t.passing), double(t.melody));
    f.pcs = ratio(t.consonance, double(t.pairs));
    f.change_rate = ratio(double(t.changes), double(t.bars));
    f.coverage = ratio(double(t.melody), double(t.melody + t.unaccompanied));
    std::size_t total = 0;
    for (const std::size_t n : t.histogram)
        total += n;
    for (const std::size_t n : t.histogram)
        if (n > 0) {
            const double p = double(n) / double(total);
            f.entropy -= p * std::log(p);
        }
    return f;
}

Fit mean_fit(std::span<const FitTally> songs) {
    Fit mean;
    std::size_t n = 0;
    for (const FitTally& t : songs) {
        if (t.melody == 0)
            continue;
        const Fit f = fit_of(t);
        mean.note_in_chord += f.note_in_chord;
        mean.strict += f.strict;
        mean.ctnctr += f.ctnctr;
        mean.pcs += f.pcs;
        mean.change_rate += f.change_rate;
        mean.entropy += f.entropy;
        mean.coverage += f.coverage;
        ++n;
    }
    if (n == 0)
        return mean;
    for (double* v : {&mean.note_in_chord, &mean.strict, &mean.ctnctr, &mean.pcs, &mean.change_rate,
                      &mean.entropy, &mean.coverage})
        *v /= double(n);
    return mean;
}

} // namespace duet::judge
