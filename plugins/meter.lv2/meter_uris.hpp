#pragma once

// The Duet Meter's public vocabulary, for hosts and UIs: the plugin's URI, its port symbols, the
// atom objects it sends on `notify`, and the bits of its `valid` output. Self-contained: no LV2 or
// Duet header is needed to include it.
//
// notify carries one atom:Object per event (frame-stamped in an atom:Sequence):
//   meter:Reset — a new take begins (activation, the reset trigger, or new grid settings): forget
//                 every bar received so far. No properties.
//   meter:Bar   — one bar's results. Sent when the bar's window closes (L_b + tolerance); if its
//                 phase difference could not be known yet (the partner's next heavy beat decides
//                 it), sent once more when that is decided. A host keeps the latest object per
//                 bar number. Within a cycle's sequence every object is stamped with the cycle's
//                 last frame.
//                 Properties (absent when the metric has no value, e.g. a missed heavy beat):
//                   number                atom:Long, 1-based
//                   line                  atom:Double, the bar line L_b, s
//                   humanBeat, partnerBeat  atom:Double, the voices' heavy beats, s
//                   timeGap               atom:Double, TG = humanBeat − partnerBeat, s
//                   humanProgression, partnerProgression  atom:Double, heavy beat − that of the
//                                         previous bar, s
//                   phaseDifference       atom:Double, φH − φR at the human's heavy beat, rad
//                   phaseLocking          atom:Double, synchronisation index (0..1) of the phase
//                                         samples taken so far up to this bar's
// Times are seconds since the plugin was activated, counted in frames of its own clock.

namespace duet::plugins::meter {

namespace uris {
inline constexpr const char* plugin = "http://duet-music.org/plugins/meter";

inline constexpr const char* Bar = "http://duet-music.org/plugins/meter#Bar";
inline constexpr const char* Reset = "http://duet-music.org/plugins/meter#Reset";

inline constexpr const char* number = "http://duet-music.org/plugins/meter#number";
inline constexpr const char* line = "http://duet-music.org/plugins/meter#line";
inline constexpr const char* humanBeat = "http://duet-music.org/plugins/meter#humanBeat";
inline constexpr const char* partnerBeat = "http://duet-music.org/plugins/meter#partnerBeat";
inline constexpr const char* timeGap = "http://duet-music.org/plugins/meter#timeGap";
inline constexpr const char* humanProgression =
    "http://duet-music.org/plugins/meter#humanProgression";
inline constexpr const char* partnerProgression =
    "http://duet-music.org/plugins/meter#partnerProgression";
inline constexpr const char* phaseDifference =
    "http://duet-music.org/plugins/meter#phaseDifference";
inline constexpr const char* phaseLocking = "http://duet-music.org/plugins/meter#phaseLocking";
} // namespace uris

/// Port symbols (the JACK port names under jalv; stable across versions).
namespace symbols {
inline constexpr const char* human_in = "human_in";
inline constexpr const char* partner_in = "partner_in";
inline constexpr const char* piano_in = "piano_in";
inline constexpr const char* notify = "notify";
inline constexpr const char* mode = "mode";
inline constexpr const char* split_key = "split_key";
inline constexpr const char* tempo = "tempo";
inline constexpr const char* beats_per_bar = "beats_per_bar";
inline constexpr const char* tolerance = "tolerance";
inline constexpr const char* reset = "reset";
inline constexpr const char* last_tg = "last_tg";
inline constexpr const char* mean_abs_tg = "mean_abs_tg";
inline constexpr const char* si = "si";
inline constexpr const char* mae = "mae";
inline constexpr const char* sae = "sae";
inline constexpr const char* entropy = "entropy";
inline constexpr const char* bars_measured = "bars_measured";
inline constexpr const char* valid = "valid";
inline constexpr const char* grid = "grid";
} // namespace symbols

/// Values of the `mode` control.
namespace modes {
inline constexpr float two_inputs = 0.0f; ///< human_in and partner_in
inline constexpr float split = 1.0f;      ///< piano_in: keys >= split_key human, below partner
} // namespace modes

/// Values of the `grid` control.
namespace grids {
inline constexpr float follow = 0.0f; ///< the bar lines follow the human's downbeats
inline constexpr float steady = 1.0f; ///< a steady tempo from the human's first keystroke
} // namespace grids

/// Bits of the `valid` output: set when the output of that name holds a measured value. An output
/// without a value reads 0 (LV2 hosts handle NaN badly).
namespace valid_bits {
inline constexpr unsigned last_tg = 1u << 0;
inline constexpr unsigned mean_abs_tg = 1u << 1;
inline constexpr unsigned si = 1u << 2;
inline constexpr unsigned mae = 1u << 3;
inline constexpr unsigned sae = 1u << 4;
inline constexpr unsigned entropy = 1u << 5;
} // namespace valid_bits

} // namespace duet::plugins::meter
