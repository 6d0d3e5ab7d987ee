#include "host/parameter_info.hpp"

#include "host/world.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <locale>
#include <sstream>

#include <lv2/atom/atom.h>

namespace duet::host {

namespace {

/// The first value of `property` of `subject`, or null (to be freed).
LilvNode* first_value(const World& world, const LilvNode* subject, const LilvNode* property) {
    return lilv_world_get(world.lilv(), subject, property, nullptr);
}

std::optional<ParameterType> type_of(const std::string& range) {
    if (range == LV2_ATOM__String || range == LV2_ATOM__Path || range == LV2_ATOM__URI)
        return ParameterType::string;
    if (range == LV2_ATOM__Int)
        return ParameterType::integer;
    if (range == LV2_ATOM__Float)
        return ParameterType::floating;
    if (range == LV2_ATOM__Bool)
        return ParameterType::boolean;
    return std::nullopt;
}

std::optional<double> number_of(LilvNode* node) {
    std::optional<double> value;
    if (node != nullptr && (lilv_node_is_float(node) || lilv_node_is_int(node)))
        value = lilv_node_as_float(node);
    lilv_node_free(node);
    return value;
}

} // namespace

std::vector<ParameterInfo> describe_parameters(const World& world, const LilvPlugin* plugin) {
    const Nodes& nodes = world.nodes();
    std::vector<ParameterInfo> found;
    LilvNodes* writable = lilv_world_find_nodes(world.lilv(), lilv_plugin_get_uri(plugin),
                                                nodes.patch_writable, nullptr);
    LILV_FOREACH(nodes, i, writable) {
        const LilvNode* parameter = lilv_nodes_get(writable, i);
        if (!lilv_node_is_uri(parameter))
            continue;
        ParameterInfo info;
        info.uri = node_text(parameter);
        info.range_uri = take_node_text(first_value(world, parameter, nodes.rdfs_range));
        const std::optional<ParameterType> type = type_of(info.range_uri);
        if (!type)
            continue; // a type the host cannot send: not offered
        info.type = *type;
        info.label = take_node_text(first_value(world, parameter, nodes.rdfs_label));
        if (info.label.empty())
            info.label = info.uri;
        info.comment = take_node_text(first_value(world, parameter, nodes.rdfs_comment));
        if (info.type == ParameterType::integer || info.type == ParameterType::floating) {
            info.minimum = number_of(first_value(world, parameter, nodes.lv2_minimum));
            info.maximum = number_of(first_value(world, parameter, nodes.lv2_maximum));
        }
        found.push_back(std::move(info));
    }
    lilv_nodes_free(writable);
    std::sort(found.begin(), found.end(),
              [](const ParameterInfo& a, const ParameterInfo& b) { return a.uri < b.uri; });
    return found;
}

std::optional<std::string> parameter_problem(const ParameterInfo& info,
                                             const ParameterValue& value) {
    const bool fits =
        (info.type == ParameterType::string && std::holds_alternative<std::string>(value)) ||
        (info.type == ParameterType::integer && std::holds_alternative<std::int32_t>(value)) ||
        (info.type == ParameterType::floating && std::holds_alternative<float>(value)) ||
        (info.type == ParameterType::boolean && std::holds_alternative<bool>(value));
    if (!fits)
        return info.label + " takes " +
               (info.type == ParameterType::string     ? "text"
                : info.type == ParameterType::integer  ? "a whole number"
                : info.type == ParameterType::floating ? "a number"
                                                       : "on or off");
    if (const auto* text = std::get_if<std::string>(&value)) {
        if (text->find('\0') != std::string::npos)
            return info.label + " cannot hold a NUL character";
        return std::nullopt;
    }
    double number = 0.0;
    if (const auto* i = std::get_if<std::int32_t>(&value))
        number = *i;
    else if (const auto* f = std::get_if<float>(&value))
        number = *f;
    else
        return std::nullopt;
    if (!std::isfinite(number))
        return info.label + " takes a finite number";
    if ((info.minimum && number < *info.minimum) || (info.maximum && number > *info.maximum)) {
        std::ostringstream out;
        out << info.label << " takes " << info.minimum.value_or(-INFINITY) << " to "
            << info.maximum.value_or(INFINITY) << ", not " << number;
        return out.str();
    }
    return std::nullopt;
}

std::string parameter_text(const ParameterValue& value) {
    if (const auto* text = std::get_if<std::string>(&value))
        return *text;
    if (const auto* i = std::get_if<std::int32_t>(&value))
        return std::to_string(*i);
    if (const auto* b = std::get_if<bool>(&value))
        return *b ? "1" : "0";
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out << std::get<float>(value);
    return out.str();
}

std::optional<ParameterValue> parameter_from_text(const ParameterInfo& info,
                                                  const std::string& text) {
    switch (info.type) {
    case ParameterType::string:
        return ParameterValue{text};
    case ParameterType::boolean:
        if (text == "1" || text == "true" || text == "on")
            return ParameterValue{true};
        if (text == "0" || text == "false" || text == "off")
            return ParameterValue{false};
        return std::nullopt;
    case ParameterType::integer: {
        std::int32_t number = 0;
        const char* end = text.data() + text.size();
        const auto [at, error] = std::from_chars(text.data(), end, number);
        if (text.empty() || error != std::errc() || at != end)
            return std::nullopt;
        return ParameterValue{number};
    }
    case ParameterType::floating: {
        std::istringstream in(text);
        in.imbue(std::locale::classic());
        float number = 0.0f;
        in >> number;
        if (text.empty() || in.fail() || !in.eof())
            return std::nullopt;
        return ParameterValue{number};
    }
    }
    return std::nullopt;
}

} // namespace duet::host
