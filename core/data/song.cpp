#include "data/song.hpp"

#include "data/annotations.hpp"
#include "data/data_error.hpp"
#include "data/time_warp.hpp"
#include "midi/midi_file.hpp"

#include <algorithm>
#include <cstdio>

namespace duet::data {
namespace {

int song_id_of(const std::filesystem::path& folder) {
    const std::string name = folder.filename().string();
    const bool numeric =
        !name.empty() && name.size() <= 6 &&
        std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!numeric)
        throw DataError(folder.string(), 0, "the folder name is not a song number");
    return std::stoi(name);
}

std::filesystem::path existing_file(const std::filesystem::path& path) {
    if (!std::filesystem::is_regular_file(path))
        throw DataError(path.string(), 0, "missing file");
    return path;
}

midi::Sequence read_midi(const std::filesystem::path& path) {
    try {
        return midi::read_file(path);
    } catch (const midi::MidiFileError& e) {
        throw DataError(path.string(), 0, e.problem());
    }
}

std::string time_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f s", seconds);
    return text;
}

/// A track's notes transposed by the key at each onset and stretched.
std::vector<midi::Note> prepare_notes(const midi::Track& track, const std::vector<KeySegment>& keys,
                                      const BeatWarp& warp, const std::filesystem::path& source) {
    std::vector<midi::Note> notes;
    notes.reserve(track.notes.size());
    for (midi::Note note : track.notes) {
        const int pitch = note.pitch + key_at(keys, note.on).shift_to_c();
        if (pitch < 0 || pitch > 127)
            throw DataError(source.string(), 0,
                            "track " + track.name + ": the note at " + time_text(note.on) +
                                " leaves the MIDI range when transposed to C (" +
                                std::to_string(pitch) + ")");
        note.pitch = static_cast<std::uint8_t>(pitch);
        note.on = warp(note.on);
        note.off = warp(note.off);
        notes.push_back(note);
    }
    std::stable_sort(notes.begin(), notes.end(),
                     [](const midi::Note& a, const midi::Note& b) { return a.on < b.on; });
    return notes;
}

const midi::Track& required_track(const midi::Sequence& sequence, std::string_view name,
                                  const std::filesystem::path& source) {
    const midi::Track* track = sequence.find_track(name);
    if (!track)
        throw DataError(source.string(), 0, "has no " + std::string(name) + " track");
    return *track;
}

std::vector<Bar> bars_between_downbeats(const std::vector<Beat>& beats, const BeatWarp& warp) {
    std::vector<Bar> bars;
    std::optional<std::size_t> previous;
    for (std::size_t i = 0; i < beats.size(); ++i) {
        if (!beats[i].downbeat)
            continue;
        if (previous)
            bars.push_back({warp(beats[*previous].time), warp(beats[i].time),
                            static_cast<int>(i - *previous)});
        previous = i;
    }
    return bars;
}

} // namespace

Song load_song(const std::filesystem::path& folder) {
    Song song;
    song.id = song_id_of(folder);
    song.folder = folder;
    const auto midi_path = existing_file(folder / (folder.filename().string() + ".mid"));
    const auto beats = read_beats(existing_file(folder / "beat_midi.txt"));
    const auto chords = read_chords(existing_file(folder / "chord_midi.txt"));
    const auto keys = read_keys(existing_file(folder / "key_audio.txt"));
    const midi::Sequence sequence = read_midi(midi_path);

    std::vector<double> beat_times;
    beat_times.reserve(beats.size());
    for (const Beat& beat : beats)
        beat_times.push_back(beat.time);
    const BeatWarp warp(beat_times);

    song.melody =
        prepare_notes(required_track(sequence, "MELODY", midi_path), keys, warp, midi_path);
    song.piano = prepare_notes(required_track(sequence, "PIANO", midi_path), keys, warp, midi_path);
    if (const midi::Track* bridge = sequence.find_track("BRIDGE"))
        song.bridge = prepare_notes(*bridge, keys, warp, midi_path);
    song.bars = bars_between_downbeats(beats, warp);
    song.chords.reserve(chords.size());
    for (const AnnotatedChord& chord : chords) {
        const int shift = key_at(keys, 0.5 * (chord.start + chord.end)).shift_to_c();
        song.chords.push_back(
            {warp(chord.start), warp(chord.end), reduce_chord(chord.label, shift)});
    }
    song.keys.reserve(keys.size());
    for (const KeySegment& key : keys)
        song.keys.push_back({warp(key.start), warp(key.end), key.key});
    return song;
}

ChordReductionCounts count_reductions(const Song& song) {
    ChordReductionCounts counts{};
    for (const ChordSegment& segment : song.chords)
        ++counts[static_cast<std::size_t>(segment.chord.reduction)];
    return counts;
}

} // namespace duet::data
