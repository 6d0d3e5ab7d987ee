#include "engine/performance.hpp"

#include "accompany/humanize.hpp"
#include "score/melody_file.hpp"

#include <algorithm>
#include <cmath>

namespace duet::engine {

Performance perform(const PlayerSettings& player, const std::filesystem::path& melody_path) {
    Performance p;
    p.melody_path = melody_path;
    const score::Melody melody = score::load_melody(melody_path);
    p.bpm = melody.bpm;
    p.beats_per_bar = melody.beats_per_bar;
    std::vector<midi::Note> notes = melody.notes;
    const double first = notes.front().on;
    for (auto& n : notes) {
        n.on -= first;
        n.off -= first;
        n.channel = 0;
    }
    accompany::HumanizeOptions human;
    human.bpm = p.bpm;
    human.beats_per_bar = p.beats_per_bar;
    human.drift = player.drift;
    human.drift_period_bars = player.drift_period_bars;
    human.jitter = player.jitter;
    human.seed = player.seed;
    human.accelerate_at_bar = player.accelerate_at_bar;
    human.accelerate_by = player.accelerate_by;
    p.notes = accompany::humanize(notes, human);
    // Jitter may move the first onset before 0: the player's offsets start at 0.
    double earliest = 0.0;
    for (const auto& n : p.notes)
        earliest = std::min(earliest, n.on);
    for (auto& n : p.notes) {
        n.on -= earliest;
        n.off -= earliest;
    }
    // The melody's bars: up to the bar line at or after its last note-off (a release within a
    // sixteenth note after a bar line belongs to the bar before), then a bar's rest.
    double end = 0.0;
    for (const auto& n : notes)
        end = std::max(end, n.off);
    const double bar = p.bar_seconds();
    const double sixteenth = 1.0 / (4.0 * p.beats_per_bar);
    p.loop_period = (std::max(1.0, std::ceil(end / bar - sixteenth)) + 1.0) * bar;
    return p;
}

} // namespace duet::engine
