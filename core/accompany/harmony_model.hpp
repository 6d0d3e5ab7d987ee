#pragma once

#include "music/chord.hpp"
#include "music/token.hpp"

#include <array>

namespace duet::accompany {

/// How pop harmony moves, sixteenth by sixteenth of a 4/4 bar: when a chord gives way to another
/// and to which. The listening chooser's hidden Markov model: a chord holds from one sixteenth to
/// the next unless it changes, with a probability that depends on where in the bar it is, and a
/// change goes to the next chord by a bigram.
struct HarmonyModel {
    /// P(the chord changes on this step | a chord sounded on the step before), by step 0..15.
    std::array<double, music::kStepsPerBar> change_at{};
    /// P(next chord | a change from this chord), rows and columns by index(Chord); rows sum to 1.
    std::array<std::array<double, music::kChordCount>, music::kChordCount> after{};
    /// α: the share of melody sixteenths that are tones of the chord sounding under them.
    double chord_tone_share = 0.7;

    /// Learnt from the training part of POP909's song split (seed 909): every sixteenth of the
    /// labelled 4-beat bars of 727 songs, add-one smoothed. `duet-cli judge --harmony-model`
    /// prints it again from the data set.
    static const HarmonyModel& pop909() noexcept;
};

} // namespace duet::accompany
