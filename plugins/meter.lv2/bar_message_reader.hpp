#pragma once
// Reading the meter's notify messages (meter_uris.hpp), for a host: what BarMessageWriter writes.
#include "../common/aligned_atom.hpp"
#include "meter_uris.hpp"

#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <lv2/atom/atom.h>
#include <lv2/atom/util.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::meter {

/// One object the meter sent on `notify`, decoded.
struct BarMessage {
    enum class Kind { reset, bar };
    Kind kind = Kind::reset;
    std::int64_t frame = 0;  ///< on the host's clock
    std::int64_t number = 0; ///< bars only
    std::optional<double> line, human_beat, partner_beat, time_gap, human_progression,
        partner_progression, phase_difference, phase_locking;
};

/// Decodes atoms of the meter's notify vocabulary, with URIDs mapped once (by the host's map).
class BarMessageReader {
public:
    /// `map(uri)` maps a URI as the plugin's map does.
    template <class Map>
    explicit BarMessageReader(Map&& map)
        : object_(map(LV2_ATOM__Object)), double_(map(LV2_ATOM__Double)),
          long_(map(LV2_ATOM__Long)), bar_(map(uris::Bar)), reset_(map(uris::Reset)),
          number_(map(uris::number)),
          doubles_{{map(uris::line), &BarMessage::line},
                   {map(uris::humanBeat), &BarMessage::human_beat},
                   {map(uris::partnerBeat), &BarMessage::partner_beat},
                   {map(uris::timeGap), &BarMessage::time_gap},
                   {map(uris::humanProgression), &BarMessage::human_progression},
                   {map(uris::partnerProgression), &BarMessage::partner_progression},
                   {map(uris::phaseDifference), &BarMessage::phase_difference},
                   {map(uris::phaseLocking), &BarMessage::phase_locking}} {}

    /// The message in atom `type` of `size` bytes of `body` (an atom's body, any alignment), sent
    /// at `frame`; nullopt, with `problem` saying why, when it is not a meter:Reset or meter:Bar
    /// object of known properties of the right types.
    std::optional<BarMessage> read(std::int64_t frame, LV2_URID type, const std::uint8_t* body,
                                   std::uint32_t size, std::string& problem) const {
        const std::optional<std::vector<std::uint64_t>> aligned =
            aligned_object(object_, type, body, size, problem);
        if (!aligned)
            return std::nullopt;
        const auto* object = aligned_atom_of<LV2_Atom_Object>(*aligned);
        BarMessage message;
        message.frame = frame;
        if (object->body.otype == reset_) {
            message.kind = BarMessage::Kind::reset;
        } else if (object->body.otype == bar_) {
            message.kind = BarMessage::Kind::bar;
        } else {
            problem = "an object of unknown type";
            return std::nullopt;
        }
        LV2_ATOM_OBJECT_FOREACH(object, property) {
            if (message.kind == BarMessage::Kind::reset) {
                problem = "a meter:Reset object with properties";
                return std::nullopt;
            }
            if (property->key == number_ && property->value.type == long_) {
                message.number = reinterpret_cast<const LV2_Atom_Long*>(&property->value)->body;
                continue;
            }
            const auto field = doubles_.find(property->key);
            if (field == doubles_.end() || property->value.type != double_) {
                problem = "a meter:Bar property of unknown key or type";
                return std::nullopt;
            }
            message.*(field->second) =
                reinterpret_cast<const LV2_Atom_Double*>(&property->value)->body;
        }
        return message;
    }

private:
    LV2_URID object_, double_, long_, bar_, reset_, number_;
    std::map<LV2_URID, std::optional<double> BarMessage::*> doubles_;
};

/// The bar messages among `messages`, the latest per bar number, in bar order (what a host UI
/// keeps: a bar is sent again when a late keystroke changes it).
inline std::vector<BarMessage> latest_per_bar(const std::vector<BarMessage>& messages) {
    std::map<std::int64_t, BarMessage> latest;
    for (const BarMessage& message : messages)
        if (message.kind == BarMessage::Kind::bar)
            latest[message.number] = message;
    std::vector<BarMessage> bars;
    for (const auto& [number, message] : latest)
        bars.push_back(message);
    return bars;
}

} // namespace duet::plugins::meter
