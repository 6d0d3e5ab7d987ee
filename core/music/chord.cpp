#include "music/chord.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace duet::music {
namespace {

struct ChordSpelling {
    std::string_view name;
    int root;  ///< pitch class
    int third; ///< semitones above the root
    int fifth; ///< semitones above the root
};

constexpr std::array<ChordSpelling, kChordCount> kSpellings = {{
    {"C", 0, 4, 7},
    {"Dm", 2, 3, 7},
    {"Em", 4, 3, 7},
    {"F", 5, 4, 7},
    {"G", 7, 4, 7},
    {"Am", 9, 3, 7},
    {"Bdim", 11, 3, 6},
}};

const ChordSpelling& spelling(Chord c) {
    const int i = index(c);
    if (i < 0 || i >= kChordCount)
        throw std::invalid_argument("music::Chord: value " + std::to_string(i) +
                                    " is not one of the 7 chord classes");
    return kSpellings[static_cast<std::size_t>(i)];
}

int to_pitch_class(int value) {
    return ((value % 12) + 12) % 12;
}

} // namespace

std::string_view name(Chord c) {
    return spelling(c).name;
}

std::optional<Chord> chord_from_name(std::string_view text) {
    for (Chord c : kAllChords)
        if (spelling(c).name == text)
            return c;
    return std::nullopt;
}

std::array<int, 3> pitch_classes(Chord c) {
    const ChordSpelling& s = spelling(c);
    return {s.root, to_pitch_class(s.root + s.third), to_pitch_class(s.root + s.fifth)};
}

unsigned pitch_class_mask(Chord c) noexcept {
    const int i = index(c);
    if (i < 0 || i >= kChordCount)
        return 0;
    unsigned mask = 0;
    for (const int pc : pitch_classes(c)) // a valid chord: pitch_classes does not throw
        mask |= 1U << pc;
    return mask;
}

std::optional<Chord> chord_from_pitch_class_mask(unsigned mask) noexcept {
    for (const Chord chord : kAllChords)
        if (pitch_class_mask(chord) == mask)
            return chord;
    return std::nullopt;
}

int consonance(int melody_pitch_class, int chord_pitch_class) noexcept {
    switch (std::abs(melody_pitch_class - chord_pitch_class)) {
    case 0:
    case 3:
    case 4:
    case 7:
    case 8:
    case 9:
        return 1;
    case 5:
        return 0;
    default:
        return -1;
    }
}

std::array<int, 3> voicing(Chord c, int octave) {
    const ChordSpelling& s = spelling(c);
    const int root = 12 * (octave + 1) + s.root;
    const std::array<int, 3> keys = {root, root + s.third, root + s.fifth};
    if (keys[0] < 0 || keys[2] > 127)
        throw std::out_of_range("music::voicing: " + std::string(s.name) + " in octave " +
                                std::to_string(octave) + " leaves the MIDI range 0..127");
    return keys;
}

std::optional<Chord> chord_from_pitch_classes(int a, int b, int c) {
    std::array<int, 3> wanted = {to_pitch_class(a), to_pitch_class(b), to_pitch_class(c)};
    std::ranges::sort(wanted);
    for (Chord chord : kAllChords) {
        std::array<int, 3> have = pitch_classes(chord);
        std::ranges::sort(have);
        if (have == wanted)
            return chord;
    }
    return std::nullopt;
}

} // namespace duet::music
