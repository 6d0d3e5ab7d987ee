#pragma once

#include <cstdint>

namespace duet::plugins::meter {

/// The meter's ports, as numbered by lv2:index in meter.ttl.
enum PortIndex : std::uint32_t {
    port_human_in = 0,  ///< atom:Sequence of MIDI, the human's keyboard (two-input mode)
    port_partner_in,    ///< atom:Sequence of MIDI, the partner: robot, synth, second pianist
    port_piano_in,      ///< atom:Sequence of MIDI, one keyboard split at split_key (split mode)
    port_notify,        ///< atom:Sequence out: meter:Reset and meter:Bar objects
    port_mode,          ///< control in: modes::two_inputs or modes::split
    port_split_key,     ///< control in: MIDI key 0..127, the lowest key of the human's part
    port_tempo,         ///< control in: BPM of the bar grid
    port_beats_per_bar, ///< control in: beats per bar of the grid
    port_tolerance,     ///< control in: heavy-beat tolerance, s
    port_reset,         ///< control in: trigger, a rising edge starts a new take
    port_last_tg,       ///< control out: TG of the last complete bar, s
    port_mean_abs_tg,   ///< control out: mean |TG| over measured bars, s
    port_si,            ///< control out: synchronisation index so far
    port_mae,           ///< control out: MAE of matched keystrokes, s
    port_sae,           ///< control out: SAE of matched keystrokes, s
    port_entropy,       ///< control out: entropy of the keystroke deviations, bits
    port_bars_measured, ///< control out: complete bars with heavy beats of both voices
    port_valid,         ///< control out: valid_bits of the outputs holding values
    port_grid,          ///< control in: grids::follow or grids::steady
    port_count
};

} // namespace duet::plugins::meter
