#include "judge/render.hpp"

#include "accompany/engine.hpp"
#include "accompany/offline.hpp"

#include <algorithm>
#include <stdexcept>

namespace duet::judge {

namespace {

/// The engine's clock starts this long before the phrase's first downbeat.
constexpr double kLeadIn = 0.5;

} // namespace

std::vector<PhraseRender> render_song(const data::Song& song, std::span<const Phrase> phrases,
                                      std::span<const std::vector<Frame>> frames,
                                      model::ChordModel* lstm, const RenderSettings& settings) {
    if (frames.size() != phrases.size())
        throw std::invalid_argument("judge::render_song: the frames of every phrase");
    accompany::Engine engine(settings.sample_rate, settings.accompanist, lstm);
    engine.set_chooser_tuning(settings.tuning);
    std::vector<PhraseRender> renders;
    for (std::size_t p = 0; p < phrases.size(); ++p) {
        const Phrase& phrase = phrases[p];
        // Song time t is engine time t - origin.
        const double origin =
            song.bars[phrase.first].start - (double(engine.now()) / settings.sample_rate + kLeadIn);
        std::vector<midi::Note> melody =
            phrase_melody(song, phrase, settings.accompanist.tolerance);
        for (midi::Note& n : melody) {
            n.on -= origin;
            n.off -= origin;
        }
        const std::uint64_t corrections_before = engine.corrections();
        const auto input = accompany::to_messages(melody, settings.sample_rate);
        const accompany::OfflineRun run =
            accompany::run_offline(engine, input, settings.period, 30.0);
        std::vector<midi::Note> chords = accompany::to_notes(run.chords, settings.sample_rate);
        for (midi::Note& n : chords) {
            n.on += origin;
            n.off += origin;
        }

        PhraseRender out;
        const SoundingChords sounding(chords);
        out.chords.reserve(frames[p].size());
        for (const Frame& f : frames[p])
            out.chords.push_back(sounding.at(f.time));
        std::vector<double> onsets;
        for (const midi::Note& n : chords)
            if (onsets.empty() || n.on > onsets.back() + 1e-6)
                onsets.push_back(n.on);
        out.strokes = onsets.size();
        out.corrections = static_cast<std::size_t>(engine.corrections() - corrections_before);
        for (std::size_t bar = phrase.first + 1; bar < phrase.end; ++bar) {
            const double line = song.bars[bar].start;
            const auto it = std::lower_bound(onsets.begin(), onsets.end(), line - 0.1);
            if (it != onsets.end() && *it < line + 0.1)
                out.downbeat_gaps.push_back(*it - line);
        }
        renders.push_back(std::move(out));
    }
    return renders;
}

} // namespace duet::judge
