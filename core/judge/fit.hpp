#pragma once

#include "judge/frames.hpp"
#include "midi/note.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace duet::judge {

/// What sounds as harmony at each moment: the pitch-class set (12 bits, bit k = pitch class k) of
/// the accompaniment's sounding notes, piecewise constant between note boundaries.
class SoundingChords {
public:
    SoundingChords() = default;
    explicit SoundingChords(std::span<const midi::Note> notes);
    /// The set sounding at `time` (0: nothing).
    [[nodiscard]] unsigned at(double time) const;

private:
    std::vector<double> starts_;  ///< segment starts, ascending
    std::vector<unsigned> masks_; ///< the set from each start to the next
};

/// The chord a predictor sounds at each frame, as pitch-class sets parallel to the frames.
using FrameChords = std::vector<unsigned>;

/// The set of `chord`, or 0 without one.
unsigned mask_of(std::optional<music::Chord> chord);

/// The counts behind the fit metrics of one predictor over some frames (a song, or several).
/// Frames with a melody rest count only towards the chord-sequence figures; melody frames with
/// nothing sounding are counted as unaccompanied and left out of the fit ratios.
struct FitTally {
    std::size_t melody = 0;        ///< melody frames with a chord sounding
    std::size_t unaccompanied = 0; ///< melody frames with nothing sounding
    std::size_t chord_tone = 0;    ///< n_c
    std::size_t passing = 0;       ///< n_p: non-chord tones resolving within a whole tone
    std::size_t labelled = 0;      ///< melody frames with an annotated vocabulary chord ...
    std::size_t strict = 0;        ///< ... whose sounding set is exactly that chord
    double consonance = 0.0;       ///< the PCS sum over (melody frame, chord tone) pairs ...
    std::size_t pairs = 0;         ///< ... and their count
    std::size_t bars = 0;          ///< bars scored
    std::size_t changes = 0;       ///< chord changes (a new non-empty set unlike the last one)
    /// Frames per sounding chord: the seven triads by index, then any other set.
    std::array<std::size_t, music::kChordCount + 1> histogram{};
};

/// Scores `chords` (parallel to `frames`) into `tally`. Frames must be in time order; a change
/// is counted within each run of consecutive bars, so separate phrases are scored one call each.
void score(std::span<const Frame> frames, std::span<const unsigned> chords, FitTally& tally);

/// The fit metrics of one song (or one pooled tally).
struct Fit {
    double note_in_chord = 0.0; ///< n_c / (n_c + n_n)
    double strict = 0.0;        ///< strict / labelled
    double ctnctr = 0.0;        ///< (n_c + n_p) / (n_c + n_n)
    double pcs = 0.0;           ///< mean consonance per (melody frame, chord tone) pair
    double change_rate = 0.0;   ///< changes per bar
    double entropy = 0.0;       ///< CHE: -Σ p ln p over the chord histogram, nats
    double coverage = 0.0;      ///< melody frames accompanied / melody frames
};
Fit fit_of(const FitTally& tally);

/// The mean of per-song metrics (songs with no scored melody frame left out), as the literature
/// reports note-in-chord.
Fit mean_fit(std::span<const FitTally> songs);

} // namespace duet::judge
