#include "score/score.hpp"

#include <gtest/gtest.h>

namespace duet::score {
namespace {

TEST(Score, NotesGetTimesFromTempoAndLengths) {
    // tempo 120: a beat lasts 0.5 s. C4 1 -> [0, 0.5); r 0.5 -> silence; F#4 1.5 -> [0.75, 1.5);
    // Bb3 1 -> [1.5, 2.0). The bar check after 4 beats passes.
    const auto s = parse("title T\ntempo 120\nmeter 4/4\nC4 1 r 0.5 F#4 3/2 Bb3 1 |\n", "t.txt");
    ASSERT_EQ(s.notes.size(), 3u);
    EXPECT_EQ(s.title, "T");
    EXPECT_EQ(s.notes[0].pitch, 60);
    EXPECT_DOUBLE_EQ(s.notes[0].on, 0.0);
    EXPECT_DOUBLE_EQ(s.notes[0].off, 0.5);
    EXPECT_EQ(s.notes[1].pitch, 66);
    EXPECT_DOUBLE_EQ(s.notes[1].on, 0.75);
    EXPECT_DOUBLE_EQ(s.notes[1].off, 1.5);
    EXPECT_EQ(s.notes[2].pitch, 58);
    EXPECT_DOUBLE_EQ(s.notes[2].on, 1.5);
    EXPECT_DOUBLE_EQ(s.length_beats, 4.0);
}

TEST(Score, CommentsStartAtWordBoundariesOnly) {
    const auto s = parse("# a comment\nF#4 4 | # F# above is a sharp, this is a comment\n", "t");
    ASSERT_EQ(s.notes.size(), 1u);
    EXPECT_EQ(s.notes[0].pitch, 66);
}

TEST(Score, VelocityAppliesToFollowingNotes) {
    const auto s = parse("velocity 40\nC4 2\nvelocity 100\nD4 2 |\n", "t");
    EXPECT_EQ(s.notes[0].velocity, 40);
    EXPECT_EQ(s.notes[1].velocity, 100);
}

TEST(Score, MeterSetsTheBarCheck) {
    // 3/4: a bar holds three quarter beats; 6/8 holds 6 eighths = 3 quarter beats.
    EXPECT_NO_THROW(parse("meter 3/4\nC4 1 D4 2 |\n", "t"));
    EXPECT_NO_THROW(parse("meter 6/8\nC4 1.5 D4 1.5 |\n", "t"));
    EXPECT_THROW(parse("meter 3/4\nC4 1 D4 1 E4 1 F4 1 |\n", "t"), ScoreError);
}

void expect_error(const std::string& text, const std::string& fragment) {
    try {
        parse(text, "bad.txt");
        FAIL() << "no error for: " << text;
    } catch (const ScoreError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("bad.txt"), std::string::npos) << what;
        EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
}

TEST(Score, BadInputIsNamedWithItsLine) {
    expect_error("C4 1 D4 1 |\n", "bad.txt:1: bar check");
    expect_error("tempo 100\nH4 1\n", "bad.txt:2: 'H4' is not a note");
    expect_error("C 1\n", "no octave");
    expect_error("C4\n", "has no length");
    expect_error("C4 x\n", "is not a number");
    expect_error("C4 0\n", "must be positive");
    expect_error("C4 1/0\n", "divides by zero");
    expect_error("G9 1 C#10 1\n", "outside the MIDI range");
    expect_error("C1596117041 1\n", "outside the MIDI range"); // found by fuzz_score: no overflow
    expect_error("tempo 5\n", "tempo must be");
    expect_error("meter 4/3\n", "not a time signature");
    expect_error("C4 1\ntempo 90\n", "before the first note");
    expect_error("velocity 0\n", "velocity must be");
    expect_error("# only a comment\n", "no notes");
    expect_error("C4 999999999\n", "longer than");
}

TEST(Score, MissingFileAndFolderAreErrors) {
    EXPECT_THROW(read_file("/nonexistent/score.txt"), ScoreError);
    EXPECT_THROW(read_file("/"), ScoreError);
}

} // namespace
} // namespace duet::score

namespace duet::score {
namespace {

TEST(Score, ChordsAreWrittenBarByBarSharingEachBarEqually) {
    const Score s = parse("C4 4 | D4 4 | E4 4 |\nchords C | G C |\nchords - |\n", "t");
    ASSERT_EQ(s.chords.size(), 4u);
    EXPECT_EQ(s.chords[0].chord, music::Chord::C);
    EXPECT_DOUBLE_EQ(s.chords[0].start, 0.0);
    EXPECT_DOUBLE_EQ(s.chords[0].end, 4.0);
    EXPECT_EQ(s.chords[1].chord, music::Chord::G);
    EXPECT_DOUBLE_EQ(s.chords[1].start, 4.0);
    EXPECT_DOUBLE_EQ(s.chords[1].end, 6.0);
    EXPECT_EQ(s.chords[2].chord, music::Chord::C);
    EXPECT_DOUBLE_EQ(s.chords[2].start, 6.0);
    EXPECT_FALSE(s.chords[3].chord); // '-': no chord
    EXPECT_DOUBLE_EQ(s.chords[3].end, 12.0);
}

TEST(Score, BadChordsAreNamedWithTheirLine) {
    const auto error = [](const std::string& text) {
        try {
            parse(text, "t");
        } catch (const ScoreError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(error("C4 4 |\nchords Cmaj7 |\n").find("t:2: 'Cmaj7' is not a chord"),
              std::string::npos);
    EXPECT_NE(error("C4 4 |\nchords C G F Am Dm |\n").find("at most four"), std::string::npos);
    EXPECT_NE(error("C4 4 |\nchords C\n").find("no closing '|'"), std::string::npos);
    EXPECT_NE(error("C4 4 |\nchords C | G |\n").find("past the melody"), std::string::npos);
    EXPECT_NE(error("C4 4 |\nchords | C |\n").find("at least one chord"), std::string::npos);
}

} // namespace
} // namespace duet::score
