#include "host_clock.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include <lv2/atom/util.h>
#include <lv2/time/time.h>

namespace duet::plugins {

namespace {
LV2_URID map_uri(const LV2_URID_Map& map, const char* uri) {
    return map.map(map.handle, uri);
}
} // namespace

HostClock::HostClock(const LV2_URID_Map& map) noexcept
    : sequence_(map_uri(map, LV2_ATOM__Sequence)), object_(map_uri(map, LV2_ATOM__Object)),
      blank_(map_uri(map, LV2_ATOM__Blank)), position_(map_uri(map, LV2_TIME__Position)),
      frame_(map_uri(map, LV2_TIME__frame)), speed_(map_uri(map, LV2_TIME__speed)),
      long_(map_uri(map, LV2_ATOM__Long)), float_(map_uri(map, LV2_ATOM__Float)),
      double_(map_uri(map, LV2_ATOM__Double)), int_(map_uri(map, LV2_ATOM__Int)) {}

std::int64_t HostClock::skipped(const LV2_Atom_Sequence* sequence,
                                std::int64_t processed) noexcept {
    if (sequence == nullptr)
        return 0;
    // Hosts may hand over sequences aligned to 4 bytes only: every header and body is copied out
    // before it is read.
    LV2_Atom header{};
    std::memcpy(&header, sequence, sizeof header);
    if (header.type != sequence_ || header.size < sizeof(LV2_Atom_Sequence_Body))
        return 0;
    const auto* at = reinterpret_cast<const std::uint8_t*>(sequence) + sizeof(LV2_Atom_Sequence);
    const std::uint8_t* end =
        reinterpret_cast<const std::uint8_t*>(sequence) + sizeof(LV2_Atom) + header.size;
    std::int64_t moved = 0;
    while (static_cast<std::size_t>(end - at) >= sizeof(LV2_Atom_Event)) {
        LV2_Atom_Event event{};
        std::memcpy(&event, at, sizeof event);
        const std::uint8_t* body = at + sizeof(LV2_Atom_Event);
        const auto room = static_cast<std::size_t>(end - body);
        if (event.body.size > room)
            break; // a truncated event ends the sequence
        at = body +
             std::min<std::size_t>((std::size_t{event.body.size} + 7u) & ~std::size_t{7}, room);
        if ((event.body.type != object_ && event.body.type != blank_) ||
            event.body.size > sizeof(object_copy_) - sizeof(LV2_Atom) ||
            event.body.size < sizeof(LV2_Atom_Object_Body))
            continue;
        // The object, aligned, for LV2's own reader.
        std::memcpy(object_copy_, &event.body, sizeof(LV2_Atom));
        std::memcpy(reinterpret_cast<std::uint8_t*>(object_copy_) + sizeof(LV2_Atom), body,
                    event.body.size);
        const auto* object = reinterpret_cast<const LV2_Atom_Object*>(object_copy_);
        if (object->body.otype != position_)
            continue;
        const LV2_Atom* frame = nullptr;
        const LV2_Atom* speed = nullptr;
        lv2_atom_object_get(object, frame_, &frame, speed_, &speed, 0);
        if (frame == nullptr || frame->type != long_ || frame->size < sizeof(std::int64_t))
            continue;
        if (speed != nullptr) {
            double value = 1.0;
            if (speed->type == float_ && speed->size >= sizeof(float))
                value = reinterpret_cast<const LV2_Atom_Float*>(speed)->body;
            else if (speed->type == double_ && speed->size >= sizeof(double))
                value = reinterpret_cast<const LV2_Atom_Double*>(speed)->body;
            else if (speed->type == int_ && speed->size >= sizeof(std::int32_t))
                value = reinterpret_cast<const LV2_Atom_Int*>(speed)->body;
            if (value == 0.0 || !std::isfinite(value))
                continue; // a stopped transport says nothing of time passing
        }
        // The host's frame at the period's first frame.
        const std::int64_t host = reinterpret_cast<const LV2_Atom_Long*>(frame)->body -
                                  std::max<std::int64_t>(event.time.frames, 0);
        const std::int64_t now = processed + moved;
        if (!known_ || host - now < offset_) {
            offset_ = host - now; // the first position, or a clock that went back
            known_ = true;
            continue;
        }
        moved += host - now - offset_;
    }
    return moved;
}

} // namespace duet::plugins
