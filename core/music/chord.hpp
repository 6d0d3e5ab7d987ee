#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace duet::music {

/// The chord vocabulary of the paper's Table II: the diatonic triads of C major. The functions
/// below that take a Chord throw std::invalid_argument for a value outside the enumeration.
enum class Chord : std::uint8_t { C, Dm, Em, F, G, Am, Bdim };
inline constexpr int kChordCount = 7;
inline constexpr std::array<Chord, kChordCount> kAllChords = {
    Chord::C, Chord::Dm, Chord::Em, Chord::F, Chord::G, Chord::Am, Chord::Bdim};

constexpr int index(Chord c) {
    return static_cast<int>(c);
}

/// "C", "Dm", "Em", "F", "G", "Am", "Bdim".
std::string_view name(Chord c);
/// Parses a name produced by name(); nullopt otherwise.
std::optional<Chord> chord_from_name(std::string_view name);

/// Pitch classes (0 = C) of root, third and fifth.
std::array<int, 3> pitch_classes(Chord c);

/// The chord's pitch classes as a 12-bit set (bit k: pitch class k, 0 = C); 0 for a value
/// outside the enumeration.
unsigned pitch_class_mask(Chord c) noexcept;
/// The triad whose pitch classes are exactly `mask` (as pitch_class_mask gives it), if any: the
/// notes of any voicing or doubling of it, and no other.
std::optional<Chord> chord_from_pitch_class_mask(unsigned mask) noexcept;

/// The pitch consonance (PCS, Yeh et al. 2021) of a melody pitch class against one chord tone,
/// reading the interval as the reference code does (|a - b| without folding): 0, 3, 4, 7, 8, 9
/// semitones consonant (+1), 5 neutral (0), any other dissonant (-1).
int consonance(int melody_pitch_class, int chord_pitch_class) noexcept;

/// Root-position MIDI voicing with the root in the given octave (MIDI octave: C4 = 60 is octave 4),
/// e.g. voicing(Chord::Am, 3) = {57, 60, 64}. Throws std::out_of_range when a key leaves 0..127.
std::array<int, 3> voicing(Chord c, int octave);

/// The triad (in C) with exactly these three pitch classes in any order, if there is one. Each
/// argument is taken mod 12, so MIDI pitches may be passed as they are; a repeated pitch class
/// matches no triad.
std::optional<Chord> chord_from_pitch_classes(int a, int b, int c);

} // namespace duet::music
