#include "robot/take_cues.hpp"

#include "music/chord.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace duet::robot {

TakeCuesError::TakeCuesError(const std::string& source, const std::string& problem)
    : std::runtime_error(source + ": " + problem) {}

namespace {

using json = nlohmann::json;

double time_value(const json& v, const std::string& source, const std::string& what) {
    if (!v.is_number())
        throw TakeCuesError(source, what + " is not a number");
    const double t = v.get<double>();
    if (!std::isfinite(t) || t < 0.0)
        throw TakeCuesError(source, what + " is not a finite time >= 0");
    return t;
}

/// The pitch classes of a stroke's keys as a 12-bit set.
unsigned key_mask(const json& keys, const std::string& source, const std::string& where) {
    if (!keys.is_array())
        throw TakeCuesError(source, where + ".keys is missing or not an array");
    unsigned mask = 0;
    for (const json& key : keys) {
        if (!key.is_number_integer() || key.get<std::int64_t>() < 0 ||
            key.get<std::int64_t>() > 127)
            throw TakeCuesError(source, where + ".keys holds something not a MIDI note 0..127");
        mask |= 1u << (key.get<int>() % 12);
    }
    return mask;
}

double take_lead(const json& doc, const std::string& source) {
    const auto controls = doc.find("accompanist_controls");
    if (controls == doc.end() || !controls->is_object())
        throw TakeCuesError(source, "no \"accompanist_controls\" object (not a take.json of "
                                    "duet-cli render or of a rehearsal)");
    const auto lead = controls->find("lead");
    if (lead == controls->end())
        throw TakeCuesError(source, "no \"accompanist_controls.lead\"");
    return time_value(*lead, source, "accompanist_controls.lead");
}

} // namespace

TakeCues parse_take_cues(std::string_view text, const std::string& source) {
    const json doc = json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded())
        throw TakeCuesError(source, "not JSON");
    if (!doc.is_object())
        throw TakeCuesError(source, "not a take (the top level is not an object)");
    TakeCues out;
    out.lead = take_lead(doc, source);
    const auto strokes = doc.find("strokes");
    if (strokes == doc.end() || !strokes->is_array())
        throw TakeCuesError(source, "no \"strokes\" array");
    if (strokes->size() > 100000)
        throw TakeCuesError(source, "more than 100,000 strokes");
    double last = -1.0;
    for (std::size_t i = 0; i < strokes->size(); ++i) {
        const json& stroke = (*strokes)[i];
        const std::string where = "strokes[" + std::to_string(i) + "]";
        if (!stroke.is_object())
            throw TakeCuesError(source, where + " is not an object");
        const auto time = stroke.find("time");
        if (time == stroke.end())
            throw TakeCuesError(source, where + ".time is missing");
        const double t = time_value(*time, source, where + ".time");
        if (t < last)
            throw TakeCuesError(source, where + ".time: strokes out of time order");
        last = t;
        const auto keys = stroke.find("keys");
        const auto chord = music::chord_from_pitch_class_mask(
            key_mask(keys == stroke.end() ? json() : *keys, source, where));
        if (!chord) {
            ++out.not_triads;
            continue;
        }
        out.cues.push_back({std::max(0.0, t - out.lead), {*chord, t}});
    }
    return out;
}

TakeCues read_take_cues(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw TakeCuesError(path.string(), "cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    if (text.str().size() > (64u << 20))
        throw TakeCuesError(path.string(), "over 64 MiB: not a take");
    return parse_take_cues(text.str(), path.string());
}

} // namespace duet::robot
