// The bundled tunes played through the engine at the default settings (listening, the shipped
// LSTM), beside the chords a pianist writes for them (their `chords` lines), and bars worked out
// by hand. Bars are counted from 0 here: bar 1 is the tune's second bar, its first with a chord.
#include "judge/fit.hpp"
#include "judge/frames.hpp"
#include "judge/references.hpp"
#include "judge/render.hpp"
#include "judge/score_song.hpp"
#include "model/lstm_chord_model.hpp"
#include "support/paths.hpp"

#include <map>

#include <gtest/gtest.h>

namespace duet::judge {
namespace {

using music::Chord;

struct Played {
    data::Song song;
    std::map<std::pair<std::size_t, int>, unsigned> sounding; ///< (bar, step) -> set
    FitTally listening, paper, tonic, labels;
};

Played play(const std::string& tune) {
    static model::LstmChordModel lstm =
        model::LstmChordModel::load(test::resource("models/chord-lstm.duetlstm"));
    Played p;
    p.song = song_from_score(score::read_file(test::resource("melodies/" + tune + ".txt").string()),
                             tune);
    const std::vector<Phrase> cut = phrases(p.song);
    std::vector<std::vector<Frame>> frames;
    for (const Phrase& phrase : cut)
        frames.push_back(phrase_frames(p.song, phrase));
    RenderSettings listening;
    RenderSettings paper;
    paper.accompanist.harmony = accompany::Harmony::bar;
    const auto heard = render_song(p.song, cut, frames, &lstm, listening);
    const auto bar_rule = render_song(p.song, cut, frames, &lstm, paper);
    const HarmonyStatistics statistics{accompany::HarmonyModel::pop909(), Chord::C};
    for (std::size_t i = 0; i < cut.size(); ++i) {
        score(frames[i], heard[i].chords, p.listening);
        score(frames[i], bar_rule[i].chords, p.paper);
        score(frames[i], reference_chords(Reference::tonic, p.song, cut[i], frames[i], statistics),
              p.tonic);
        score(frames[i],
              reference_chords(Reference::annotated, p.song, cut[i], frames[i], statistics),
              p.labels);
        for (std::size_t f = 0; f < frames[i].size(); ++f)
            p.sounding[{frames[i][f].bar, frames[i][f].step}] = heard[i].chords[f];
    }
    return p;
}

bool holds(unsigned set, int pitch_class) {
    return (set >> pitch_class) & 1U;
}

TEST(BundledTunes, ListeningFitsEachTuneBetterThanTheTonicAndThePapersBarChord) {
    for (const char* tune : {"ode_to_joy", "twinkle_twinkle", "frere_jacques", "jingle_bells"}) {
        SCOPED_TRACE(tune);
        const Played p = play(tune);
        const double listening = fit_of(p.listening).note_in_chord;
        EXPECT_GT(fit_of(p.labels).note_in_chord, 0.7); // the written chords fit their tune
        EXPECT_GT(listening, fit_of(p.paper).note_in_chord);
        EXPECT_GE(listening, fit_of(p.tonic).note_in_chord - 0.1);
        EXPECT_GT(listening, 0.6);
        EXPECT_DOUBLE_EQ(fit_of(p.listening).coverage, 1.0);
    }
}

// Twinkle, bar 2 (A A G, written F C): the A cannot be known before it sounds, but from its
// second sixteenth on a chord holding A sounds under it, and the G half note is under a chord
// holding G.
TEST(BundledTunes, TwinkleHearsItsFirstAUnderAChordHoldingA) {
    const Played p = play("twinkle_twinkle");
    for (int step = 2; step < 8; ++step)
        EXPECT_TRUE(holds(p.sounding.at({1, step}), 9)) << "step " << step;
    for (int step = 10; step < 16; ++step)
        EXPECT_TRUE(holds(p.sounding.at({1, step}), 7)) << "step " << step;
}

// Jingle Bells, bar 5 (F F F F after a bar of E held under C, written F): the F's are heard under
// a chord holding F from the second beat on.
TEST(BundledTunes, JingleBellsTurnsToFForItsBarOfFs) {
    const Played p = play("jingle_bells");
    for (int step = 4; step < 16; ++step)
        EXPECT_TRUE(holds(p.sounding.at({4, step}), 5)) << "step " << step;
}

// Frère Jacques, bars 5 to 8 (G A G F E C twice, C G C twice; written C throughout): the round
// stays on C, its passing notes do not move it.
TEST(BundledTunes, FrereJacquesStaysOnCThroughItsRunningEighths) {
    const Played p = play("frere_jacques");
    for (std::size_t bar = 4; bar < 8; ++bar)
        for (int step = 0; step < 16; ++step)
            EXPECT_EQ(p.sounding.at({bar, step}), music::pitch_class_mask(Chord::C))
                << "bar " << bar << " step " << step;
}

} // namespace
} // namespace duet::judge
