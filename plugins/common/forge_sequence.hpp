#pragma once
// One cycle's output sequence written with LV2's forge. Real-time safe.
#include <cstddef>
#include <cstdint>

#include <lv2/atom/forge.h>
#include <lv2/urid/urid.h>

namespace duet::plugins {

/// Begun on an output port's buffer (whose atom.size the host set to its capacity), written while
/// there is room, closed once per cycle.
class ForgeSequence {
public:
    /// Maps the atom URIs the forge needs (at instantiation, not real-time).
    explicit ForgeSequence(const LV2_URID_Map& map) {
        lv2_atom_forge_init(&forge_, const_cast<LV2_URID_Map*>(&map));
    }

    /// Starts the cycle's sequence in `port`; a null port or one too small for an empty sequence
    /// takes no events.
    void begin(LV2_Atom_Sequence* port) noexcept {
        open_ = false;
        if (port == nullptr || port->atom.size < sizeof(LV2_Atom_Sequence))
            return;
        lv2_atom_forge_set_buffer(&forge_, reinterpret_cast<std::uint8_t*>(port), port->atom.size);
        open_ = lv2_atom_forge_sequence_head(&forge_, &frame_, 0) != 0;
    }
    /// Closes the sequence (once per begin()).
    void end() noexcept {
        if (open_)
            lv2_atom_forge_pop(&forge_, &frame_);
        open_ = false;
    }
    /// Whether `bytes` more fit in the open sequence.
    bool has_room(std::size_t bytes) const noexcept {
        return open_ && forge_.size - forge_.offset >= bytes;
    }
    LV2_Atom_Forge& forge() noexcept { return forge_; }

private:
    LV2_Atom_Forge forge_{};
    LV2_Atom_Forge_Frame frame_{};
    bool open_ = false;
};

} // namespace duet::plugins
