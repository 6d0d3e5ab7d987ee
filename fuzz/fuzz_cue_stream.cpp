// Fuzzes the cue stream's reader (midi::cue_lead::Reader): any sequence of three-byte messages is
// read without a fault, and whatever lead or retime it yields lies within what the controller
// pairs can hold. Each retime it yields, written again, reads back the same.
#include "midi/cue_lead.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

namespace {

void check(double seconds) {
    if (!(seconds >= 0.0 && seconds <= duet::midi::cue_lead::max_seconds))
        std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace duet::midi;
    cue_lead::Reader reader;
    for (std::size_t i = 0; i + 3 <= size; i += 3) {
        MidiEvent e;
        e.frame = static_cast<std::uint32_t>(i);
        e.size = 3;
        e.bytes = {data[i], data[i + 1], data[i + 2]};
        reader.read(e);
        if (const auto lead = reader.lead())
            check(*lead);
        if (const auto retime = reader.take_retime()) {
            check(retime->from);
            check(retime->to);
            std::array<MidiEvent, cue_lead::retime_events> again{};
            if (cue_lead::write_retime(*retime, 0, data[i] & 0x0F, again) != again.size())
                std::abort();
            cue_lead::Reader echo;
            for (const MidiEvent& m : again)
                echo.read(m);
            const auto back = echo.take_retime();
            if (!back || back->from != retime->from || back->to != retime->to)
                std::abort();
        }
    }
    return 0;
}
