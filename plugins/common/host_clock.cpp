#include "host_clock.hpp"

#include "midi_input.hpp"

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
    std::int64_t moved = 0;
    // Hosts may hand over sequences aligned to 4 bytes only: the walker copies each header out,
    // and an object is copied out aligned before it is read.
    for_each_event(sequence, sequence_, [&](const LV2_Atom_Event& event, const std::uint8_t* body) {
        if ((event.body.type != object_ && event.body.type != blank_) ||
            event.body.size > sizeof(object_copy_) - sizeof(LV2_Atom) ||
            event.body.size < sizeof(LV2_Atom_Object_Body))
            return;
        // The object, aligned, for LV2's own reader.
        std::memcpy(object_copy_, &event.body, sizeof(LV2_Atom));
        std::memcpy(reinterpret_cast<std::uint8_t*>(object_copy_) + sizeof(LV2_Atom), body,
                    event.body.size);
        const auto* object = reinterpret_cast<const LV2_Atom_Object*>(object_copy_);
        if (object->body.otype != position_)
            return;
        const LV2_Atom* frame = nullptr;
        const LV2_Atom* speed = nullptr;
        lv2_atom_object_get(object, frame_, &frame, speed_, &speed, 0);
        if (frame == nullptr || frame->type != long_ || frame->size < sizeof(std::int64_t))
            return;
        if (speed != nullptr) {
            double value = 1.0;
            if (speed->type == float_ && speed->size >= sizeof(float))
                value = reinterpret_cast<const LV2_Atom_Float*>(speed)->body;
            else if (speed->type == double_ && speed->size >= sizeof(double))
                value = reinterpret_cast<const LV2_Atom_Double*>(speed)->body;
            else if (speed->type == int_ && speed->size >= sizeof(std::int32_t))
                value = reinterpret_cast<const LV2_Atom_Int*>(speed)->body;
            if (value == 0.0 || !std::isfinite(value))
                return; // a stopped transport says nothing of time passing
        }
        // The host's frame at the period's first frame.
        const std::int64_t host = reinterpret_cast<const LV2_Atom_Long*>(frame)->body -
                                  std::max<std::int64_t>(event.time.frames, 0);
        const std::int64_t now = processed + moved;
        if (!known_ || host - now < offset_) {
            offset_ = host - now; // the first position, or a clock that went back
            known_ = true;
            return;
        }
        moved += host - now - offset_;
    });
    return moved;
}

} // namespace duet::plugins
