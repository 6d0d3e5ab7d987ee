#include "music/chord.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace duet::music {
namespace {

TEST(Chord, NamesFollowTableTwo) {
    EXPECT_EQ(name(Chord::C), "C");
    EXPECT_EQ(name(Chord::Dm), "Dm");
    EXPECT_EQ(name(Chord::Em), "Em");
    EXPECT_EQ(name(Chord::F), "F");
    EXPECT_EQ(name(Chord::G), "G");
    EXPECT_EQ(name(Chord::Am), "Am");
    EXPECT_EQ(name(Chord::Bdim), "Bdim");
}

TEST(Chord, NameRoundTripsAndRejectsOthers) {
    for (Chord c : kAllChords)
        EXPECT_EQ(chord_from_name(name(c)), c);
    EXPECT_EQ(chord_from_name("c"), std::nullopt); // names are exact
    EXPECT_EQ(chord_from_name("Bm"), std::nullopt);
    EXPECT_EQ(chord_from_name(""), std::nullopt);
    EXPECT_EQ(chord_from_name("C "), std::nullopt);
}

// Table II: C = C E G (0 4 7), Dm = D F A (2 5 9), Em = E G B (4 7 11), F = F A C (5 9 0),
// G = G B D (7 11 2), Am = A C E (9 0 4), Bdim = B D F (11 2 5); root, third, fifth.
TEST(Chord, PitchClassesFollowTableTwo) {
    EXPECT_EQ(pitch_classes(Chord::C), (std::array<int, 3>{0, 4, 7}));
    EXPECT_EQ(pitch_classes(Chord::Dm), (std::array<int, 3>{2, 5, 9}));
    EXPECT_EQ(pitch_classes(Chord::Em), (std::array<int, 3>{4, 7, 11}));
    EXPECT_EQ(pitch_classes(Chord::F), (std::array<int, 3>{5, 9, 0}));
    EXPECT_EQ(pitch_classes(Chord::G), (std::array<int, 3>{7, 11, 2}));
    EXPECT_EQ(pitch_classes(Chord::Am), (std::array<int, 3>{9, 0, 4}));
    EXPECT_EQ(pitch_classes(Chord::Bdim), (std::array<int, 3>{11, 2, 5}));
}

// Root in octave o sits at 12 (o + 1) + root: C4 = 60 -> 60 64 67; Am3: 48 + 9 = 57 -> 57 60 64;
// Bdim4: 71 -> 71 74 77 (minor third 3, diminished fifth 6); G2: 36 + 7 = 43 -> 43 47 50.
TEST(Chord, VoicingIsRootPosition) {
    EXPECT_EQ(voicing(Chord::C, 4), (std::array<int, 3>{60, 64, 67}));
    EXPECT_EQ(voicing(Chord::Am, 3), (std::array<int, 3>{57, 60, 64}));
    EXPECT_EQ(voicing(Chord::Bdim, 4), (std::array<int, 3>{71, 74, 77}));
    EXPECT_EQ(voicing(Chord::G, 2), (std::array<int, 3>{43, 47, 50}));
    EXPECT_EQ(voicing(Chord::Dm, 4), (std::array<int, 3>{62, 65, 69}));
}

TEST(Chord, VoicingKeysMatchPitchClasses) {
    for (Chord c : kAllChords) {
        const auto keys = voicing(c, 4);
        const auto classes = pitch_classes(c);
        for (int i = 0; i < 3; ++i)
            EXPECT_EQ(keys[i] % 12, classes[i]) << name(c);
        EXPECT_LT(keys[0], keys[1]);
        EXPECT_LT(keys[1], keys[2]);
    }
}

// Octave -1 puts C at 12 * 0 + 0 = 0, the lowest key; C9 = 120 -> 120 124 127 just fits, while
// Dm9 = 122 -> 122 125 129 and C-2 = -12 do not.
TEST(Chord, VoicingOutsideMidiRangeThrows) {
    EXPECT_EQ(voicing(Chord::C, -1), (std::array<int, 3>{0, 4, 7}));
    EXPECT_EQ(voicing(Chord::C, 9), (std::array<int, 3>{120, 124, 127}));
    EXPECT_THROW(voicing(Chord::Dm, 9), std::out_of_range);
    EXPECT_THROW(voicing(Chord::C, -2), std::out_of_range);
}

TEST(Chord, FromPitchClassesInAnyOrder) {
    EXPECT_EQ(chord_from_pitch_classes(0, 4, 7), Chord::C);
    EXPECT_EQ(chord_from_pitch_classes(7, 0, 4), Chord::C);
    EXPECT_EQ(chord_from_pitch_classes(9, 5, 2), Chord::Dm);
    EXPECT_EQ(chord_from_pitch_classes(11, 4, 7), Chord::Em);
    EXPECT_EQ(chord_from_pitch_classes(0, 5, 9), Chord::F);
    EXPECT_EQ(chord_from_pitch_classes(2, 7, 11), Chord::G);
    EXPECT_EQ(chord_from_pitch_classes(4, 9, 0), Chord::Am);
    EXPECT_EQ(chord_from_pitch_classes(5, 11, 2), Chord::Bdim);
    for (Chord c : kAllChords) {
        const auto pcs = pitch_classes(c);
        EXPECT_EQ(chord_from_pitch_classes(pcs[2], pcs[1], pcs[0]), c) << name(c);
    }
}

// A set of pitch classes is a triad only when it is exactly one: the robot plays no other.
TEST(Chord, FromPitchClassMaskIsTheInverseOfTheMask) {
    for (Chord c : kAllChords)
        EXPECT_EQ(chord_from_pitch_class_mask(pitch_class_mask(c)), c) << name(c);
    EXPECT_EQ(chord_from_pitch_class_mask(0), std::nullopt);
    EXPECT_EQ(chord_from_pitch_class_mask(1u << 0 | 1u << 4), std::nullopt); // C E
    EXPECT_EQ(chord_from_pitch_class_mask(pitch_class_mask(Chord::C) | 1u << 11), std::nullopt);
    EXPECT_EQ(chord_from_pitch_class_mask(1u << 2 | 1u << 6 | 1u << 9), std::nullopt); // D F# A
}

// MIDI pitches are taken mod 12: E4 G4 C5 = 64 67 72 -> 4 7 0 = C (first inversion).
TEST(Chord, FromPitchClassesAcceptsMidiPitches) {
    EXPECT_EQ(chord_from_pitch_classes(64, 67, 72), Chord::C);
    EXPECT_EQ(chord_from_pitch_classes(57, 60, 64), Chord::Am);
}

// Not in the vocabulary: D major (2 6 9, F# is not diatonic), C minor (0 3 7), a cluster (0 1 2),
// a doubled pitch class (0 0 4, C C E), the same class three times.
TEST(Chord, FromPitchClassesRejectsOtherSets) {
    EXPECT_EQ(chord_from_pitch_classes(2, 6, 9), std::nullopt);
    EXPECT_EQ(chord_from_pitch_classes(0, 3, 7), std::nullopt);
    EXPECT_EQ(chord_from_pitch_classes(0, 1, 2), std::nullopt);
    EXPECT_EQ(chord_from_pitch_classes(0, 0, 4), std::nullopt);
    EXPECT_EQ(chord_from_pitch_classes(60, 72, 64), std::nullopt);
    EXPECT_EQ(chord_from_pitch_classes(7, 7, 7), std::nullopt);
}

TEST(Chord, ValueOutsideEnumerationThrows) {
    const auto bogus = static_cast<Chord>(7);
    EXPECT_THROW(name(bogus), std::invalid_argument);
    EXPECT_THROW(pitch_classes(bogus), std::invalid_argument);
    EXPECT_THROW(voicing(bogus, 4), std::invalid_argument);
}

TEST(Chord, IndexFollowsDeclarationOrder) {
    for (int i = 0; i < kChordCount; ++i)
        EXPECT_EQ(index(kAllChords[static_cast<std::size_t>(i)]), i);
}

TEST(Consonance, ReadsTheIntervalUnfoldedAsTheReferenceCodeDoes) {
    EXPECT_EQ(consonance(0, 0), 1);
    EXPECT_EQ(consonance(0, 4), 1);
    EXPECT_EQ(consonance(0, 7), 1);
    EXPECT_EQ(consonance(0, 9), 1); // a minor third below, unfolded
    EXPECT_EQ(consonance(9, 0), 1);
    EXPECT_EQ(consonance(0, 5), 0); // the fourth
    EXPECT_EQ(consonance(7, 0), 1); // |7 - 0| = 7
    EXPECT_EQ(consonance(0, 2), -1);
    EXPECT_EQ(consonance(11, 0), -1); // 11: a semitone
    EXPECT_EQ(consonance(0, 6), -1);
    EXPECT_EQ(consonance(2, 11), 1); // |2 - 11| = 9
}

} // namespace
} // namespace duet::music
