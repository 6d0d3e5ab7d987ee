#pragma once

#include "accompany/engine.hpp"
#include "common/forge_sequence.hpp"

#include <cstddef>
#include <cstdint>

#include <lv2/atom/forge.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::accompanist {

/// Writes one cycle's notify sequence: an accompanist:Bar object (accompanist_uris.hpp) per bar
/// report, at frame 0. Real-time safe: an object is written whole or not at all.
class BarReportWriter {
public:
    /// Room one accompanist:Bar event takes.
    static constexpr std::size_t event_size = 512;

    /// Maps the URIs (at instantiation, not real-time).
    explicit BarReportWriter(const LV2_URID_Map& map);

    /// Starts the cycle's sequence in `port` (whose atom.size the host set to its capacity); a
    /// null port or one too small for an empty sequence takes no events.
    void begin(LV2_Atom_Sequence* port) noexcept;
    void end() noexcept;
    /// Writes `report`, its bar line `line_offset` frames after this cycle's first frame; false
    /// when it does not fit.
    bool write(const accompany::BarReport& report, std::int64_t line_offset) noexcept;

private:
    LV2_URID bar_, number_, played_, chord_, probabilities_, strokes_, tempo_, line_offset_,
        used_lstm_, atom_float_;
    ForgeSequence out_;
};

} // namespace duet::plugins::accompanist
