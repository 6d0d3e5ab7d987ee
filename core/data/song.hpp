#pragma once

#include "data/annotations.hpp"
#include "data/chord_label.hpp"
#include "midi/note.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace duet::data {

/// One bar: from an annotated downbeat to the next, on the stretched timeline. A bar of 4 beats
/// lasts exactly one 4/4 bar at kTargetBpm; POP909 also marks bars of 2, 3, 5, 6 ... beats.
struct Bar {
    double start = 0.0; ///< stretched s
    double end = 0.0;   ///< stretched s
    int beats = 4;      ///< annotated beats from this downbeat up to the next
    bool regular() const { return beats == 4; }
};

/// An annotated chord on the stretched timeline, transposed and reduced.
struct ChordSegment {
    double start = 0.0; ///< stretched s
    double end = 0.0;   ///< stretched s
    ReducedChord chord;
};

/// A POP909 song prepared for extraction: every note and annotation transposed so each key
/// segment's tonic is C (minor keys to A minor, by music::Key::shift_to_c of the segment holding
/// the note's onset, or a chord's midpoint) and time-stretched to kTargetBpm through the BeatWarp
/// of beat_midi.txt. Notes are sorted by onset.
struct Song {
    int id = 0;                       ///< the folder's number (POP909/001 -> 1)
    std::filesystem::path folder;     ///< where it was read from
    std::vector<midi::Note> melody;   ///< MELODY track
    std::vector<midi::Note> bridge;   ///< BRIDGE track (the sub-melody; empty if the file has none)
    std::vector<midi::Note> piano;    ///< PIANO track (the accompaniment)
    std::vector<Bar> bars;            ///< between consecutive downbeats, in order
    std::vector<ChordSegment> chords; ///< chord_midi.txt, in order
    std::vector<KeySegment> keys;     ///< key_audio.txt on the stretched timeline, in order
};

/// Reads and prepares one song folder: NNN.mid (NNN = the folder's name), beat_midi.txt,
/// chord_midi.txt and key_audio.txt. Throws DataError naming the file (and line) for a missing or
/// unreadable file, a malformed annotation line, a MIDI file without a MELODY or PIANO track, a
/// folder whose name is not a number, or a transposed pitch outside 0..127; midi::MidiFileError
/// problems are rethrown as DataError.
Song load_song(const std::filesystem::path& folder);

/// How many of the song's annotated chords ended in each ChordReduction.
ChordReductionCounts count_reductions(const Song& song);

} // namespace duet::data
