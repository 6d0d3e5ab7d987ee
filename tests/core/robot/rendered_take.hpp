#pragma once

// A bundled melody accompanied offline by the real engine, and the cue stream it sends the robot:
// shared by the robot's take simulations and the arm driver's live rehearsal.

#include "accompany/engine.hpp"
#include "accompany/offline.hpp"
#include "midi/midi_file.hpp"
#include "music/chord.hpp"
#include "robot/take_simulation.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet::robot {

struct Take {
    std::vector<TimedCue> cues;
    std::vector<double> chord_onsets; ///< the chord stream's strokes (when they should sound)
};

/// Accompanies the melody with the bare engine (template model, anticipating at `lead`, the
/// melody from t = 0.5 s), as the accompanist plugin does with the arm in the chain, and decodes
/// the cue stream: the three note-ons of a cue name its chord, which must sound `lead` later.
inline Take render(const std::string& melody, double lead) {
    const auto seq = midi::read_file(duet::test::resource("melodies/" + melody + ".mid"));
    const midi::Track* track = seq.find_track("melody");
    EXPECT_NE(track, nullptr);
    std::vector<midi::Note> notes = track->notes;
    const double first = notes.front().on;
    for (auto& n : notes) {
        n.on += 0.5 - first;
        n.off += 0.5 - first;
    }
    constexpr int kRate = 48000;
    accompany::Settings settings;
    settings.tempo_bpm = seq.tempo_map.front().bpm;
    settings.model = accompany::ModelChoice::template_baseline;
    settings.decision = accompany::DecisionMode::anticipate;
    settings.lead = lead;
    accompany::Engine engine(kRate, settings, nullptr);
    const auto run = accompany::run_offline(engine, accompany::to_messages(notes, kRate), 64);

    Take take;
    std::map<double, std::vector<int>> cue_notes;
    for (const midi::Note& n : accompany::to_notes(run.cues, kRate))
        cue_notes[n.on].push_back(n.pitch);
    for (const auto& [on, pitches] : cue_notes) {
        EXPECT_EQ(pitches.size(), 3u) << "cue at " << on;
        if (pitches.size() != 3)
            continue;
        const auto chord =
            music::chord_from_pitch_classes(pitches[0] % 12, pitches[1] % 12, pitches[2] % 12);
        EXPECT_TRUE(chord.has_value()) << "cue at " << on;
        if (chord)
            take.cues.push_back({on, {*chord, on + lead}});
    }
    for (const midi::Note& n : accompany::to_notes(run.chords, kRate))
        if (take.chord_onsets.empty() || n.on > take.chord_onsets.back() + 1e-9)
            take.chord_onsets.push_back(n.on);
    return take;
}

/// The take's first `n` strokes only (the sanitizer build runs the loop about 30 times slower).
inline Take first_strokes(Take take, std::size_t n) {
    take.cues.resize(std::min(n, take.cues.size()));
    take.chord_onsets.resize(std::min(n, take.chord_onsets.size()));
    return take;
}

} // namespace duet::robot
