#pragma once

#include "midi/note.hpp"
#include "music/chord.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace duet::score {

/// A score text that could not be read; what() names the source, the line and the problem.
class ScoreError : public std::runtime_error {
public:
    ScoreError(const std::string& source, int line, const std::string& problem);
};

/// A melody entered as text, as the bundled demo melodies are.
///
/// The format, one statement per line, '#' starts a comment:
///
///     title Ode to Joy
///     source Ludwig van Beethoven, Symphony No. 9, 4th movement (1824)
///     tempo 100          # quarter notes per minute
///     meter 4/4          # beats per bar / beat unit
///     velocity 90        # for the notes that follow (1..127)
///     E4 1 E4 1 F4 1 G4 1 | G4 1 F4 1 E4 1 D4 1 |
///
/// A note is a name A..G, an optional accidental '#' or 'b', an octave (C4 = MIDI 60), and a
/// length in beats (a number: 1, 0.5, 1.5, 3/2). `r LENGTH` is a rest. '|' is a bar check: the
/// notes since the previous bar line must fill exactly one bar, else it is an error on that line.
/// Notes are played legato: each lasts its full length.
///
/// `chords C | G | C | G C |` writes the chords a musician plays over the melody, bar by bar
/// from the first (any number of such lines, continuing one another): a bar holds one to four
/// chord names of the vocabulary (C Dm Em F G Am Bdim, in the score's key), sharing the bar
/// equally, or '-' for no chord.
struct ChordMark {
    double start = 0.0; ///< beats
    double end = 0.0;   ///< beats
    std::optional<music::Chord> chord;
};

struct Score {
    std::string title;
    std::string source;
    double bpm = 100.0;
    int beats_per_bar = 4;
    int beat_unit = 4;
    std::vector<midi::Note> notes; ///< in seconds from the first beat, sorted by onset
    double length_beats = 0.0;     ///< total length including rests
    std::vector<ChordMark> chords; ///< in order; none when the score writes no chords
};

/// Parses a score text; `source` names it in errors.
Score parse(std::string_view text, const std::string& source);

/// Reads and parses a score file.
Score read_file(const std::string& path);

} // namespace duet::score
