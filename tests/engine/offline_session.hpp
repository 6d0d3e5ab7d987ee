#pragma once
// The four-bar session the offline-rehearsal tests play, offline and on jackd.
#include "engine/offline_rehearsal.hpp"
#include "engine/session.hpp"
#include "midi/note.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace duet::engine::test {

/// Writes the melody, C E G C | C E G C | G B D G | C, at 120 BPM, and returns its path.
inline std::filesystem::path write_four_bars(const std::filesystem::path& dir) {
    const auto path = dir / "four_bars.txt";
    std::ofstream(path) << "title Four bars\ntempo 120\nmeter 4/4\nvelocity 90\n"
                           "C4 1 E4 1 G4 1 C5 1 | C4 1 E4 1 G4 1 C5 1 | G4 1 B4 1 D5 1 G5 1 | "
                           "C5 4 |\n";
    return path;
}

/// The accompanist (the template model, the paper's rule, tempo prior 120), with the robot in
/// simulation when `arm`, and the meter on a steady grid at 120 BPM; the player plays `melody`
/// steadily. `suffix` goes after every client name.
inline Session four_bar_session(const std::filesystem::path& melody, bool arm,
                                const std::string& suffix = {}) {
    Session s;
    s.plugins.push_back({"http://duet-music.org/plugins/accompanist",
                         "Duet Accompanist" + suffix,
                         {{"model", 1.0f}, {"tempo", 120.0f}, {"listen", 0.0f}},
                         "",
                         false});
    if (arm)
        s.plugins.push_back(
            {"http://duet-music.org/plugins/robot", "Duet Robot" + suffix, {}, "", false});
    s.plugins.push_back({"http://duet-music.org/plugins/meter",
                         "Duet Meter" + suffix,
                         {{"tempo", 120.0f}, {"grid", 1.0f}},
                         "",
                         false});
    s.player.enabled = true;
    s.player.client_name = "Duet Player" + suffix;
    s.player.melody = melody.string();
    s.synth.enabled = false;
    s.robot.mode = "simulation";
    return s;
}

inline OfflineOptions offline_options(std::uint32_t block) {
    OfflineOptions o;
    o.lv2_path = (duet::test::binary_dir() / "lv2").string();
    o.block_length = block;
    return o;
}

/// Notes starting within 1 ms of each other: one stroke, its time and its pitch classes sorted.
struct Stroke {
    double time = 0.0;
    std::vector<int> pitch_classes;
};

inline std::vector<Stroke> strokes_of(const std::vector<midi::Note>& notes) {
    std::vector<Stroke> strokes;
    for (const midi::Note& n : notes) {
        if (strokes.empty() || n.on - strokes.back().time > 0.001)
            strokes.push_back({n.on, {}});
        strokes.back().pitch_classes.push_back(n.pitch % 12);
    }
    for (Stroke& s : strokes)
        std::sort(s.pitch_classes.begin(), s.pitch_classes.end());
    return strokes;
}

} // namespace duet::engine::test
