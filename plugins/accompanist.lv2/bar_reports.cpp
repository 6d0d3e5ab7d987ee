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
      atom_float_(map.map(map.handle, LV2_ATOM__Float)), out_(map) {}

void BarReportWriter::begin(LV2_Atom_Sequence* port) noexcept {
    out_.begin(port);
}

void BarReportWriter::end() noexcept {
    out_.end();
}

bool BarReportWriter::write(const accompany::BarReport& r, std::int64_t line_offset) noexcept {
    if (!out_.has_room(event_size))
        return false;
    LV2_Atom_Forge* forge = &out_.forge();
    LV2_Atom_Forge_Frame object;
    lv2_atom_forge_frame_time(forge, 0);
    lv2_atom_forge_object(forge, &object, 0, bar_);
    lv2_atom_forge_key(forge, number_);
    lv2_atom_forge_long(forge, r.bar);
    lv2_atom_forge_key(forge, played_);
    lv2_atom_forge_bool(forge, r.played);
    lv2_atom_forge_key(forge, chord_);
    lv2_atom_forge_int(forge, r.played ? music::index(r.chord) : -1);
    lv2_atom_forge_key(forge, probabilities_);
    lv2_atom_forge_vector(forge, sizeof(float), atom_float_,
                          static_cast<std::uint32_t>(r.probabilities.size()),
                          r.probabilities.data());
    lv2_atom_forge_key(forge, strokes_);
    lv2_atom_forge_int(forge, r.played ? r.strokes : 0);
    lv2_atom_forge_key(forge, tempo_);
    lv2_atom_forge_double(forge, r.bpm);
    lv2_atom_forge_key(forge, line_offset_);
    lv2_atom_forge_long(forge, line_offset);
    lv2_atom_forge_key(forge, used_lstm_);
    lv2_atom_forge_bool(forge, r.used_lstm);
    lv2_atom_forge_pop(forge, &object);
    return true;
}

} // namespace duet::plugins::accompanist
