#pragma once
// Reading the accompanist's notify reports (accompanist_uris.hpp), for a host: what
// BarReportWriter writes.
#include "../common/aligned_atom.hpp"
#include "accompanist_uris.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <lv2/atom/atom.h>
#include <lv2/atom/util.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::accompanist {

/// One accompanist:Bar report, decoded.
struct BarDecision {
    std::int64_t frame = 0;  ///< when it was sent, on the host's clock
    std::int64_t number = 0; ///< the phrase's bar
    bool played = false;
    int chord = -1;                       ///< chords:: value, in C; -1 resting
    std::array<float, 7> probabilities{}; ///< the model's, in chords:: order
    int strokes = 0;
    double tempo = 0.0;           ///< BPM
    std::int64_t line_offset = 0; ///< frames from `frame` to the bar line
    bool used_lstm = false;
};

/// Decodes accompanist:Bar objects, with URIDs mapped once (by the host's map).
class BarReportReader {
public:
    template <class Map>
    explicit BarReportReader(Map&& map)
        : object_(map(LV2_ATOM__Object)), long_(map(LV2_ATOM__Long)), int_(map(LV2_ATOM__Int)),
          bool_(map(LV2_ATOM__Bool)), double_(map(LV2_ATOM__Double)), float_(map(LV2_ATOM__Float)),
          vector_(map(LV2_ATOM__Vector)), bar_(map(uris::Bar)), number_(map(uris::number)),
          played_(map(uris::played)), chord_(map(uris::chord)),
          probabilities_(map(uris::probabilities)), strokes_(map(uris::strokes)),
          tempo_(map(uris::tempo)), line_offset_(map(uris::lineOffset)),
          used_lstm_(map(uris::usedLstm)) {}

    /// The report in atom `type` of `size` bytes of `body` (any alignment), sent at `frame`;
    /// nullopt, with `problem` saying why, when it is not an accompanist:Bar object of known
    /// properties of the right types.
    std::optional<BarDecision> read(std::int64_t frame, LV2_URID type, const std::uint8_t* body,
                                    std::uint32_t size, std::string& problem) const {
        const std::optional<std::vector<std::uint64_t>> aligned =
            aligned_object(object_, type, body, size, problem);
        if (!aligned)
            return std::nullopt;
        const auto* object = aligned_atom_of<LV2_Atom_Object>(*aligned);
        if (object->body.otype != bar_) {
            problem = "an object of unknown type";
            return std::nullopt;
        }
        BarDecision d;
        d.frame = frame;
        LV2_ATOM_OBJECT_FOREACH(object, property) {
            const LV2_Atom& v = property->value;
            const auto* value = reinterpret_cast<const std::uint8_t*>(&v + 1);
            const auto as = [&](auto& out, LV2_URID wanted) {
                if (v.type != wanted || v.size < sizeof out)
                    return false;
                std::memcpy(&out, value, sizeof out);
                return true;
            };
            std::int32_t i = 0;
            bool ok = true;
            if (property->key == number_)
                ok = as(d.number, long_);
            else if (property->key == line_offset_)
                ok = as(d.line_offset, long_);
            else if (property->key == tempo_)
                ok = as(d.tempo, double_);
            else if (property->key == chord_)
                ok = as(i, int_) && (d.chord = i, true);
            else if (property->key == strokes_)
                ok = as(i, int_) && (d.strokes = i, true);
            else if (property->key == played_)
                ok = as(i, bool_) && (d.played = i != 0, true);
            else if (property->key == used_lstm_)
                ok = as(i, bool_) && (d.used_lstm = i != 0, true);
            else if (property->key == probabilities_) {
                LV2_Atom_Vector_Body vector{};
                ok = v.type == vector_ && v.size >= sizeof vector;
                if (ok)
                    std::memcpy(&vector, value, sizeof vector);
                ok = ok && vector.child_type == float_ && vector.child_size == sizeof(float) &&
                     v.size == sizeof vector + sizeof(float) * d.probabilities.size();
                if (ok)
                    std::memcpy(d.probabilities.data(), value + sizeof vector,
                                sizeof(float) * d.probabilities.size());
            } else {
                problem = "an accompanist:Bar property of unknown key";
                return std::nullopt;
            }
            if (!ok) {
                problem = "an accompanist:Bar property of the wrong type";
                return std::nullopt;
            }
        }
        return d;
    }

private:
    LV2_URID object_, long_, int_, bool_, double_, float_, vector_, bar_, number_, played_, chord_,
        probabilities_, strokes_, tempo_, line_offset_, used_lstm_;
};

} // namespace duet::plugins::accompanist
