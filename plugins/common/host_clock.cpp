#include "host_clock.hpp"

#include <algorithm>
#include <cmath>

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
    if (sequence == nullptr || sequence->atom.type != sequence_ ||
        sequence->atom.size < sizeof(LV2_Atom_Sequence_Body))
        return 0;
    std::int64_t moved = 0;
    LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
        if (event->body.type != object_ && event->body.type != blank_)
            continue;
        const auto* object = reinterpret_cast<const LV2_Atom_Object*>(&event->body);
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
                                  std::max<std::int64_t>(event->time.frames, 0);
        const std::int64_t at = processed + moved;
        if (!known_ || host - at < offset_) {
            offset_ = host - at; // the first position, or a clock that went back
            known_ = true;
            continue;
        }
        moved += host - at - offset_;
    }
    return moved;
}

} // namespace duet::plugins
