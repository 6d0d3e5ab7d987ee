#pragma once

#include "common/forge_sequence.hpp"
#include "metrics/analyzer.hpp"

#include <cstddef>
#include <cstdint>

#include <lv2/atom/forge.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::meter {

/// The URIDs of the meter's notify vocabulary (meter_uris.hpp), mapped once at instantiation.
struct MessageUrids {
    explicit MessageUrids(const LV2_URID_Map& map);

    LV2_URID bar, reset;
    LV2_URID number, line, human_beat, partner_beat, time_gap, human_progression,
        partner_progression, phase_difference, phase_locking;
};

/// Writes one cycle's notify sequence: meter:Reset and meter:Bar objects (meter_uris.hpp), all
/// stamped with the same frame. An object is written whole or not at all: each write reports
/// whether it fitted in the port's buffer, so a caller can retry it next cycle. Real-time safe.
class BarMessageWriter {
public:
    /// Room one meter:Bar event takes at most in the sequence (every property present).
    static constexpr std::size_t max_bar_event_size =
        sizeof(LV2_Atom_Event) + sizeof(LV2_Atom_Object_Body) +
        9 * (sizeof(LV2_Atom_Property_Body) + sizeof(double));
    /// Room a meter:Reset event takes.
    static constexpr std::size_t reset_event_size =
        sizeof(LV2_Atom_Event) + sizeof(LV2_Atom_Object_Body);

    /// Maps the atom URIs the forge needs (at instantiation, not real-time).
    explicit BarMessageWriter(const LV2_URID_Map& map);

    /// Starts the cycle's sequence in `port` (whose atom.size the host set to its capacity);
    /// events are stamped `frame`. A null port or one too small for an empty sequence takes no
    /// events.
    void begin(LV2_Atom_Sequence* port, std::int64_t frame) noexcept;
    /// Closes the sequence (call once per begin()).
    void end() noexcept;

    bool write_reset() noexcept;
    /// Writes `bar`'s results, leaving out the metrics without a value.
    bool write_bar(const metrics::BarResult& bar) noexcept;

private:
    bool has_room(std::size_t bytes) const noexcept;
    void write_metric(LV2_URID key, const metrics::Metric& metric) noexcept;

    MessageUrids urids_;
    ForgeSequence out_;
    LV2_Atom_Forge& forge_; ///< out_'s
    std::int64_t frame_ = 0;
};

} // namespace duet::plugins::meter
