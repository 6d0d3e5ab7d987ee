#include "judge/references.hpp"

#include "accompany/bar_memory.hpp"
#include "accompany/chord_chooser.hpp"
#include "data/bar_examples.hpp"
#include "data/melody_window.hpp"
#include "music/template_model.hpp"

#include <algorithm>
#include <cmath>

namespace duet::judge {

namespace {

constexpr std::size_t kChords = music::kChordCount;

std::size_t at(music::Chord c) {
    return static_cast<std::size_t>(music::index(c));
}

/// The chord of each bar of the phrase after its first, by a rule over bar indices.
template <typename BarRule>
FrameChords per_bar(std::span<const Frame> frames, BarRule rule) {
    FrameChords out(frames.size(), 0U);
    std::size_t bar = static_cast<std::size_t>(-1);
    unsigned mask = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (frames[i].bar != bar) {
            bar = frames[i].bar;
            mask = rule(bar);
        }
        out[i] = mask;
    }
    return out;
}

} // namespace

HarmonyStatistics learn_harmony(std::span<const data::Song> songs) {
    std::array<double, music::kStepsPerBar> stays{}, changes{};
    std::array<std::array<double, kChords>, kChords> after{};
    std::array<double, kChords> frames_of{};
    double tones = 0.0, melody = 0.0;
    for (auto& row : after)
        row.fill(1.0);
    for (const data::Song& song : songs) {
        const data::MelodyWindow window(song.melody);
        std::optional<music::Chord> last;
        for (const data::Bar& bar : song.bars) {
            if (!bar.regular()) {
                last.reset();
                continue;
            }
            const music::BarTokens tokens = window.tokens(bar.start);
            const double step = (bar.end - bar.start) / music::kStepsPerBar;
            for (int s = 0; s < music::kStepsPerBar; ++s) {
                const auto label = annotated_chord_at(song, bar.start + (s + 0.5) * step);
                if (label) {
                    frames_of[at(*label)] += 1.0;
                    const music::Token t = tokens[static_cast<std::size_t>(s)];
                    if (t != music::kRest) {
                        melody += 1.0;
                        if ((music::pitch_class_mask(*label) >> music::pitch_class(t)) & 1U)
                            tones += 1.0;
                    }
                    if (last) {
                        if (*last == *label) {
                            stays[static_cast<std::size_t>(s)] += 1.0;
                        } else {
                            changes[static_cast<std::size_t>(s)] += 1.0;
                            after[at(*last)][at(*label)] += 1.0;
                        }
                    }
                }
                last = label;
            }
        }
    }
    HarmonyStatistics statistics;
    statistics.majority = music::kAllChords[static_cast<std::size_t>(
        std::max_element(frames_of.begin(), frames_of.end()) - frames_of.begin())];
    accompany::HarmonyModel& h = statistics.model;
    for (std::size_t s = 0; s < h.change_at.size(); ++s)
        h.change_at[s] = (changes[s] + 1.0) / (changes[s] + stays[s] + 2.0);
    for (std::size_t c = 0; c < kChords; ++c) {
        after[c][c] = 0.0; // a change goes elsewhere
        double total = 0.0;
        for (const double v : after[c])
            total += v;
        for (std::size_t d = 0; d < kChords; ++d)
            h.after[c][d] = after[c][d] / total;
    }
    if (melody > 0.0)
        h.chord_tone_share = tones / melody;
    return statistics;
}

std::string_view name(Reference reference) {
    switch (reference) {
    case Reference::annotated:
        return "annotated chords (ceiling)";
    case Reference::tonic:
        return "always the tonic";
    case Reference::majority:
        return "majority class";
    case Reference::template_previous:
        return "template on the previous bar";
    case Reference::label_previous:
        return "previous bar's annotated chord";
    case Reference::template_same:
        return "template on the bar itself (sees the future)";
    case Reference::hmm:
        return "HMM forward filter";
    case Reference::hmm_smoother:
        return "HMM smoother (sees the future)";
    case Reference::repetition:
        return "repetition";
    }
    return "?";
}

bool sees_future(Reference reference) {
    return reference == Reference::annotated || reference == Reference::template_same ||
           reference == Reference::hmm_smoother;
}

FrameChords reference_chords(Reference reference, const data::Song& song, const Phrase& phrase,
                             std::span<const Frame> frames, const HarmonyStatistics& statistics) {
    switch (reference) {
    case Reference::annotated: {
        FrameChords out;
        out.reserve(frames.size());
        for (const Frame& f : frames)
            out.push_back(mask_of(f.label));
        return out;
    }
    case Reference::tonic: {
        FrameChords out;
        out.reserve(frames.size());
        for (const Frame& f : frames)
            out.push_back(mask_of(f.minor ? music::Chord::Am : music::Chord::C));
        return out;
    }
    case Reference::majority:
        return FrameChords(frames.size(), mask_of(statistics.majority));
    case Reference::label_previous: {
        const auto labels = data::bar_chords(song);
        return per_bar(frames, [&](std::size_t bar) { return mask_of(labels[bar - 1]); });
    }
    case Reference::template_previous:
    case Reference::template_same: {
        const data::MelodyWindow window(song.melody);
        const bool same = reference == Reference::template_same;
        // The template's own chord of the bar before is its `previous`, as in the engine.
        std::optional<music::Chord> previous;
        std::vector<unsigned> chords(phrase.end, 0U);
        for (std::size_t bar = phrase.first + 1; bar < phrase.end; ++bar) {
            const music::Chord c = music::TemplateModel::predict(
                window.tokens(song.bars[same ? bar : bar - 1].start), previous);
            chords[bar] = mask_of(c);
            previous = c;
        }
        return per_bar(frames, [&](std::size_t bar) { return chords[bar]; });
    }
    case Reference::hmm:
        return forward_filter(frames, statistics);
    case Reference::hmm_smoother:
        return forward_backward(frames, statistics);
    case Reference::repetition: {
        // The template on the bar that followed the latest earlier bar (anywhere before in the
        // song) alike to the one just played, as accompany::BarMemory recalls it; without one,
        // the template on the bar just played.
        const data::MelodyWindow window(song.melody);
        std::vector<music::BarTokens> tokens(phrase.end);
        for (std::size_t bar = 0; bar < phrase.end; ++bar)
            tokens[bar] = window.tokens(song.bars[bar].start);
        std::optional<music::Chord> previous;
        std::vector<unsigned> chords(phrase.end, 0U);
        for (std::size_t bar = phrase.first + 1; bar < phrase.end; ++bar) {
            std::optional<std::size_t> alike;
            if (!data::is_silent(tokens[bar - 1]))
                for (std::size_t j = bar - 1; j-- > 1 && !alike;)
                    if (accompany::BarMemory::alike(tokens[j - 1], tokens[bar - 1]) &&
                        !data::is_silent(tokens[j]))
                        alike = j;
            const music::Chord c =
                music::TemplateModel::predict(alike ? tokens[*alike] : tokens[bar - 1], previous);
            chords[bar] = mask_of(c);
            previous = c;
        }
        return per_bar(frames, [&](std::size_t bar) { return chords[bar]; });
    }
    }
    return FrameChords(frames.size(), 0U);
}

namespace {

/// The chooser as the plain HMM: no chord model, each heard sixteenth one emission.
accompany::ChordChooser plain_hmm(const HarmonyStatistics& statistics) {
    accompany::ChooserTuning plain;
    plain.model_weight = 0.0;
    plain.evidence_weight = 1.0;
    return accompany::ChordChooser(plain, statistics.model);
}

music::Token token_of(const Frame& f) {
    return f.pitch_class < 0 ? music::kRest : static_cast<music::Token>(f.pitch_class + 1);
}

} // namespace

FrameChords forward_filter(std::span<const Frame> frames, const HarmonyStatistics& statistics) {
    accompany::ChordChooser filter = plain_hmm(statistics);
    FrameChords out;
    out.reserve(frames.size());
    std::size_t last_bar = static_cast<std::size_t>(-1);
    for (const Frame& f : frames) {
        if (last_bar == static_cast<std::size_t>(-1) || f.bar > last_bar + 1) {
            filter.reset(); // a new phrase
            filter.enter(f.step);
        } else {
            filter.enter(f.step);
        }
        last_bar = f.bar;
        const model::ChordProbabilities p = filter.forecast();
        const std::size_t best =
            static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
        out.push_back(music::pitch_class_mask(music::kAllChords[best]));
        filter.hear(token_of(f));
    }
    return out;
}

FrameChords forward_backward(std::span<const Frame> frames, const HarmonyStatistics& statistics) {
    using Belief = std::array<double, kChords>;
    const std::size_t n = frames.size();
    // Forward: the filter's belief after hearing each sixteenth, and that sixteenth's emission.
    accompany::ChordChooser filter = plain_hmm(statistics);
    std::vector<Belief> forward(n), emission(n);
    music::Token last = music::kRest;
    for (std::size_t i = 0; i < n; ++i) {
        filter.enter(frames[i].step);
        const music::Token t = token_of(frames[i]);
        emission[i] = filter.emission(t, t == last);
        filter.hear(t);
        last = t;
        const model::ChordProbabilities p = filter.forecast();
        for (std::size_t c = 0; c < kChords; ++c)
            forward[i][c] = p[c];
    }
    // Backward: β_i(c) = Σ_d P(d at i+1 | c at i) e_{i+1}(d) β_{i+1}(d), normalised.
    const accompany::HarmonyModel& h = filter.harmony();
    FrameChords out(n, 0U);
    Belief beta;
    beta.fill(1.0);
    for (std::size_t i = n; i-- > 0;) {
        std::size_t best = 0;
        for (std::size_t c = 1; c < kChords; ++c)
            if (forward[i][c] * beta[c] > forward[i][best] * beta[best])
                best = c;
        out[i] = music::pitch_class_mask(music::kAllChords[best]);
        if (i == 0)
            break;
        const double q = h.change_at[static_cast<std::size_t>(frames[i].step)];
        Belief ahead{};
        double total = 0.0;
        for (std::size_t c = 0; c < kChords; ++c) {
            double sum = (1.0 - q) * emission[i][c] * beta[c];
            for (std::size_t d = 0; d < kChords; ++d)
                sum += q * h.after[c][d] * emission[i][d] * beta[d];
            ahead[c] = sum;
            total += sum;
        }
        for (std::size_t c = 0; c < kChords; ++c)
            beta[c] = total > 0.0 ? ahead[c] / total : 1.0 / kChords;
    }
    return out;
}

} // namespace duet::judge
