#include "bar_reports.hpp"

#include "accompanist_uris.hpp"
#include "music/chord.hpp"

namespace duet::plugins::accompanist {

BarReportWriter::BarReportWriter(const LV2_URID_Map& map)
    : bar_(map.map(map.handle, uris::Bar)), number_(map.map(map.handle, uris::number)),
      played_(map.map(map.handle, uris::played)), chord_(map.map(map.handle, uris::chord)),
      probabilities_(map.map(map.handle, uris::probabilities)),
      strokes_(map.map(map.handle, uris::strokes)), tempo_(map.map(map.handle, uris::tempo)),
      line_offset_(map.map(map.handle, uris::lineOffset)),
      used_lstm_(map.map(map.handle, uris::usedLstm)),
      atom_float_(map.map(map.handle, LV2_ATOM__Float)) {
    lv2_atom_forge_init(&forge_, const_cast<LV2_URID_Map*>(&map));
}

void BarReportWriter::begin(LV2_Atom_Sequence* port) noexcept {
    open_ = false;
    if (port == nullptr || port->atom.size < sizeof(LV2_Atom_Sequence))
        return;
    lv2_atom_forge_set_buffer(&forge_, reinterpret_cast<std::uint8_t*>(port), port->atom.size);
    open_ = lv2_atom_forge_sequence_head(&forge_, &sequence_frame_, 0) != 0;
}

void BarReportWriter::end() noexcept {
    if (open_)
        lv2_atom_forge_pop(&forge_, &sequence_frame_);
    open_ = false;
}

bool BarReportWriter::write(const accompany::BarReport& r, std::int64_t line_offset) noexcept {
    if (!open_ || forge_.size - forge_.offset < event_size)
        return false;
    LV2_Atom_Forge_Frame object;
    lv2_atom_forge_frame_time(&forge_, 0);
    lv2_atom_forge_object(&forge_, &object, 0, bar_);
    lv2_atom_forge_key(&forge_, number_);
    lv2_atom_forge_long(&forge_, r.bar);
    lv2_atom_forge_key(&forge_, played_);
    lv2_atom_forge_bool(&forge_, r.played);
    lv2_atom_forge_key(&forge_, chord_);
    lv2_atom_forge_int(&forge_, r.played ? music::index(r.chord) : -1);
    lv2_atom_forge_key(&forge_, probabilities_);
    lv2_atom_forge_vector(&forge_, sizeof(float), atom_float_,
                          static_cast<std::uint32_t>(r.probabilities.size()),
                          r.probabilities.data());
    lv2_atom_forge_key(&forge_, strokes_);
    lv2_atom_forge_int(&forge_, r.played ? r.strokes : 0);
    lv2_atom_forge_key(&forge_, tempo_);
    lv2_atom_forge_double(&forge_, r.bpm);
    lv2_atom_forge_key(&forge_, line_offset_);
    lv2_atom_forge_long(&forge_, line_offset);
    lv2_atom_forge_key(&forge_, used_lstm_);
    lv2_atom_forge_bool(&forge_, r.used_lstm);
    lv2_atom_forge_pop(&forge_, &object);
    return true;
}

} // namespace duet::plugins::accompanist
