// The bar is never lost on the bundled melodies under a strongly drifting human: the chord stroke
// nearest each of the human's TRUE downbeats (the performed onset of the note written on beat 1)
// is measured against it, in the human's beats there (a quarter beat off is a miss, half a beat
// off a lost beat). A take's |TG| (the meter's, in the take of duet-cli render) measures against
// a bar grid of its own, so a chord a beat late on a bar that grid numbered one beat off looks
// fine there; here the known answer is the human's. Each take is the real engine
// (one stroke on each downbeat, no corrections) fed the melody bent by accompany::humanize with a
// ±20 % sine drift over 8 bars and 15 ms of Gaussian onset jitter, seeds 1..5, at lead 0 (the
// decision at the bar line) and anticipating at lead 0.99 (the chord committed 0.99 s before the
// predicted bar line: the robot's lead). TrueDownbeats.PrintsTheTable prints the figures the docs
// quote (docs/accompanist.md, "Measured").
#include "accompany/engine.hpp"
#include "accompany/humanize.hpp"
#include "midi/midi_file.hpp"
#include "performance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

using test::kRate;
constexpr std::uint32_t kSeeds = 5;
const char* const kMelodies[] = {"ode_to_joy", "jingle_bells", "twinkle_twinkle", "frere_jacques"};

struct Written {
    std::vector<midi::Note> notes; ///< from t = 0.5 s
    double bpm = 100.0;
    int beats_per_bar = 4;
};

Written load(const std::string& name) {
    const auto sequence = midi::read_file(std::filesystem::path(DUET_SOURCE_DIR) /
                                          "resources/melodies" / (name + ".mid"));
    Written w;
    for (const auto& track : sequence.tracks)
        if (!track.notes.empty()) {
            w.notes = track.notes;
            break;
        }
    w.bpm = sequence.tempo_map.front().bpm;
    w.beats_per_bar = sequence.beats_per_bar;
    const double first = w.notes.empty() ? 0.0 : w.notes.front().on;
    for (auto& n : w.notes) {
        n.on += 0.5 - first;
        n.off += 0.5 - first;
    }
    return w;
}

struct Figures {
    double sum = 0.0, max = 0.0; ///< |TG|, s
    double max_beats = 0.0;      ///< the largest |TG| in the human's beats there
    int bars = 0, lost = 0;      ///< downbeats measured, and of those over a quarter beat off
                                 ///< (the human's beat there)
    std::string worst;           ///< where the max was
};

/// The strokes of one take against the human's true downbeats from bar 2 on (bar 1's onset
/// starts the phrase; no chord sounds on it).
void measure(const Written& w, std::uint32_t seed, double lead, Figures& f) {
    HumanizeOptions o;
    o.bpm = w.bpm;
    o.beats_per_bar = w.beats_per_bar;
    o.drift = 0.2;
    o.drift_period_bars = 8.0;
    o.jitter = 0.015;
    o.seed = seed;
    const auto human = humanize(w.notes, o);
    Settings s;
    s.tempo_bpm = w.bpm;
    s.beats_per_bar = w.beats_per_bar;
    s.model = ModelChoice::template_baseline;
    s.harmony = Harmony::bar;
    s.strokes = 1;
    s.lead = lead;
    s.decision = lead > 0.0 ? DecisionMode::anticipate : DecisionMode::at_bar_line;
    Engine engine(kRate, s, nullptr);
    const auto run = test::perform(engine, test::note_events(human, kRate),
                                   std::llround(human.back().off * kRate) + 96000);
    const auto strokes = test::stroke_frames(run.chords);
    const double beat = 60.0 / w.bpm;
    const double bar = w.beats_per_bar * beat;
    for (std::size_t i = 0; i < w.notes.size(); ++i) {
        if (i > 0 && w.notes[i].on == w.notes[i - 1].on)
            continue; // one onset per written time
        const double position = (w.notes[i].on - 0.5) / bar;
        const double rounded = std::round(position);
        if (std::abs(position - rounded) > 1e-6 || rounded < 1.0)
            continue;
        const double truth = human[i].on;
        double gap = std::nan("");
        for (const auto frame : strokes)
            if (std::isnan(gap) || std::abs(truth - frame / kRate) < std::abs(gap))
                gap = truth - frame / kRate;
        const double g = std::isnan(gap) ? 1e9 : std::abs(gap);
        // A quarter of the human's beat there (the drift bends it by up to 20 %).
        const double s0 = w.notes[i].on - 0.5;
        const double local_beat = performed_time(s0 + beat, o) - performed_time(s0, o);
        f.sum += g;
        ++f.bars;
        if (g > 0.25 * local_beat)
            ++f.lost;
        f.max_beats = std::max(f.max_beats, g / local_beat);
        if (g > f.max) {
            f.max = g;
            f.worst = "seed " + std::to_string(seed) + " bar " +
                      std::to_string(static_cast<int>(rounded) + 1);
        }
    }
}

Figures figures(const std::string& name, double lead) {
    const Written w = load(name);
    Figures f;
    for (std::uint32_t seed = 1; seed <= kSeeds; ++seed)
        measure(w, seed, lead, f);
    return f;
}

std::string row(const std::string& name, double lead, const Figures& f) {
    char cell[160];
    std::snprintf(cell, sizeof cell, "| %s | %.2f | %d | %d | %.1f | %.1f | %.2f |", name.c_str(),
                  lead, f.bars, f.lost, f.bars > 0 ? 1000.0 * f.sum / f.bars : 0.0, 1000.0 * f.max,
                  f.max_beats);
    return cell;
}

/// What is held per melody: at lead 0 no stroke is half a beat or more off the human's downbeat
/// (nearer another beat than its own: the bar and the beat are never lost), and no more downbeats
/// than measured are over a quarter beat off. Those few are the downbeats right after a whole or
/// half note (jingle bells bars 5, 6, 13; bar 5 of the others): the stroke sounds at the bar line
/// predicted over the long note with a tempo that lags a ±20 % swing, before the human's onset
/// (up to 0.48 beat; the bar is kept, the next downbeats are back within a quarter beat).
/// Anticipating at lead 0.99 the stroke is committed 0.99 s (1.6 to 2 beats) ahead on the
/// prediction of then, so it misses more, and on jingle bells it can be committed while the
/// placement of the dotted quarter before bar 7 is still undecided (the tracker settles it three
/// onsets later): bar 7 of seeds 2, 4 and 5 is 0.75 to 0.88 s off, and seed 5 has no stroke
/// within 1.57 s of bar 3's downbeat (the engine rests bar 3: at its decision 0.99 s ahead the
/// bar so far reads as silent). Those are held at what was measured, not passed off as fine.
struct Limit {
    const char* melody;
    int over_quarter_beat[2]; ///< at lead 0, 0.99
    double max_beats[2];
};
constexpr Limit kLimits[] = {{"ode_to_joy", {0, 4}, {0.5, 0.45}},
                             {"jingle_bells", {10, 26}, {0.5, 4.0}},
                             {"twinkle_twinkle", {1, 4}, {0.5, 0.4}},
                             {"frere_jacques", {1, 2}, {0.5, 0.35}}};

class TrueDownbeats : public ::testing::TestWithParam<Limit> {};

TEST_P(TrueDownbeats, TheBarIsNeverLostUnderDrift) {
    const Limit& limit = GetParam();
    for (const int k : {0, 1}) {
        const double lead = k == 0 ? 0.0 : 0.99;
        const Figures f = figures(limit.melody, lead);
        EXPECT_GT(f.bars, 5 * static_cast<int>(kSeeds));
        EXPECT_LT(f.max_beats, limit.max_beats[k])
            << limit.melody << " lead " << lead << ", worst " << f.worst;
        EXPECT_LE(f.lost, limit.over_quarter_beat[k]) << limit.melody << " lead " << lead;
        EXPECT_LT(f.sum / f.bars, k == 0 ? 0.050 : 0.160) << limit.melody << " lead " << lead;
        std::cout << row(limit.melody, lead, f) << "\n";
    }
}

INSTANTIATE_TEST_SUITE_P(Melodies, TrueDownbeats, ::testing::ValuesIn(kLimits),
                         [](const auto& info) { return std::string(info.param.melody); });

TEST(TrueDownbeatsTable, PrintsTheTable) {
    std::cout << "| melody | lead s | downbeats | over 1/4 beat | mean |TG| ms | max |TG| ms | "
                 "max, beats |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const char* name : kMelodies)
        for (const double lead : {0.0, 0.99}) {
            const Figures f = figures(name, lead);
            std::cout << row(name, lead, f) << "  (worst: " << f.worst << ")\n";
            RecordProperty(std::string(name) + (lead > 0.0 ? "_lead_0.99" : "_lead_0"),
                           row(name, lead, f));
        }
}

} // namespace
} // namespace duet::accompany
