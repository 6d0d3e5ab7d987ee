#pragma once

#include <cstdint>
#include <vector>

#include <lv2/urid/urid.h>

namespace duet::host {

/// One atom event on the host's clock: a MIDI message (type midi:MidiEvent) or another atom a
/// plugin wrote (the meter's meter:Bar objects), as a backend hands it to the owner's thread.
struct AtomEvent {
    std::int64_t frame = 0; ///< on the host's clock (JACK's frame time in 64 bits, or offline's)
    LV2_URID type = 0;
    std::vector<std::uint8_t> body;

    friend bool operator==(const AtomEvent&, const AtomEvent&) = default;
};

/// An atom event and the output port (by index) it came from.
struct PortAtomEvent {
    std::uint32_t port = 0;
    AtomEvent event;
};

} // namespace duet::host
