#include "bar_messages.hpp"

#include "meter_uris.hpp"

namespace duet::plugins::meter {

MessageUrids::MessageUrids(const LV2_URID_Map& map)
    : bar(map.map(map.handle, uris::Bar)), reset(map.map(map.handle, uris::Reset)),
      number(map.map(map.handle, uris::number)), line(map.map(map.handle, uris::line)),
      human_beat(map.map(map.handle, uris::humanBeat)),
      partner_beat(map.map(map.handle, uris::partnerBeat)),
      time_gap(map.map(map.handle, uris::timeGap)),
      human_progression(map.map(map.handle, uris::humanProgression)),
      partner_progression(map.map(map.handle, uris::partnerProgression)),
      phase_difference(map.map(map.handle, uris::phaseDifference)),
      phase_locking(map.map(map.handle, uris::phaseLocking)) {}

BarMessageWriter::BarMessageWriter(const LV2_URID_Map& map)
    : urids_(map), out_(map), forge_(out_.forge()) {}

void BarMessageWriter::begin(LV2_Atom_Sequence* port, std::int64_t frame) noexcept {
    frame_ = frame;
    out_.begin(port);
}

void BarMessageWriter::end() noexcept {
    out_.end();
}

bool BarMessageWriter::has_room(std::size_t bytes) const noexcept {
    return out_.has_room(bytes);
}

bool BarMessageWriter::write_reset() noexcept {
    if (!has_room(reset_event_size))
        return false;
    LV2_Atom_Forge_Frame object;
    lv2_atom_forge_frame_time(&forge_, frame_);
    lv2_atom_forge_object(&forge_, &object, 0, urids_.reset);
    lv2_atom_forge_pop(&forge_, &object);
    return true;
}

void BarMessageWriter::write_metric(LV2_URID key, const metrics::Metric& metric) noexcept {
    if (!metric)
        return;
    lv2_atom_forge_key(&forge_, key);
    lv2_atom_forge_double(&forge_, metric.value_or(0.0));
}

bool BarMessageWriter::write_bar(const metrics::BarResult& bar) noexcept {
    if (!has_room(max_bar_event_size))
        return false;
    LV2_Atom_Forge_Frame object;
    lv2_atom_forge_frame_time(&forge_, frame_);
    lv2_atom_forge_object(&forge_, &object, 0, urids_.bar);
    lv2_atom_forge_key(&forge_, urids_.number);
    lv2_atom_forge_long(&forge_, static_cast<std::int64_t>(bar.number));
    lv2_atom_forge_key(&forge_, urids_.line);
    lv2_atom_forge_double(&forge_, bar.line);
    write_metric(urids_.human_beat, bar.human_beat);
    write_metric(urids_.partner_beat, bar.partner_beat);
    write_metric(urids_.time_gap, bar.time_gap);
    write_metric(urids_.human_progression, bar.human_progression);
    write_metric(urids_.partner_progression, bar.partner_progression);
    write_metric(urids_.phase_difference, bar.phase_difference);
    write_metric(urids_.phase_locking, bar.running_phase_locking);
    lv2_atom_forge_pop(&forge_, &object);
    return true;
}

} // namespace duet::plugins::meter
