#include "host/port_info.hpp"

#include "host/host_error.hpp"
#include "host/world.hpp"

#include <algorithm>
#include <cmath>

namespace duet::host {
namespace {

float number(const LilvNode* node, float otherwise) {
    if (node == nullptr || !(lilv_node_is_float(node) || lilv_node_is_int(node)))
        return otherwise;
    return lilv_node_as_float(node);
}

PortKind kind_of(const Nodes& nodes, const LilvPlugin* plugin, const LilvPort* port) {
    if (lilv_port_is_a(plugin, port, nodes.lv2_control_port))
        return PortKind::control;
    if (lilv_port_is_a(plugin, port, nodes.lv2_audio_port))
        return PortKind::audio;
    if (lilv_port_is_a(plugin, port, nodes.lv2_cv_port))
        return PortKind::cv;
    if (lilv_port_is_a(plugin, port, nodes.atom_atom_port))
        return PortKind::atom;
    return PortKind::other;
}

} // namespace

std::vector<PortInfo> describe_ports(const World& world, const LilvPlugin* plugin) {
    const Nodes& nodes = world.nodes();
    const std::uint32_t count = lilv_plugin_get_num_ports(plugin);
    std::vector<PortInfo> ports(count);
    for (std::uint32_t i = 0; i < count; ++i) {
        const LilvPort* port = lilv_plugin_get_port_by_index(plugin, i);
        PortInfo& info = ports[i];
        info.index = i;
        info.symbol = node_text(lilv_port_get_symbol(plugin, port));
        info.name = take_node_text(lilv_port_get_name(plugin, port));
        if (info.name.empty())
            info.name = info.symbol;
        if (lilv_port_is_a(plugin, port, nodes.lv2_input_port))
            info.direction = PortDirection::input;
        else if (lilv_port_is_a(plugin, port, nodes.lv2_output_port))
            info.direction = PortDirection::output;
        else
            throw HostError("port " + std::to_string(i) + " ('" + info.symbol + "') of <" +
                            node_text(lilv_plugin_get_uri(plugin)) +
                            "> is neither an input nor an output");
        info.kind = kind_of(nodes, plugin, port);
        info.midi =
            info.kind == PortKind::atom && lilv_port_supports_event(plugin, port, nodes.midi_event);
        info.time_position = info.kind == PortKind::atom && info.is_input() &&
                             lilv_port_supports_event(plugin, port, nodes.time_position);
        info.connection_optional =
            lilv_port_has_property(plugin, port, nodes.lv2_connection_optional);
        if (info.is_input())
            if (LilvNodes* designations =
                    lilv_port_get_value(plugin, port, nodes.lv2_designation)) {
                info.free_wheeling = info.kind == PortKind::control &&
                                     lilv_nodes_contains(designations, nodes.lv2_free_wheeling);
                info.patch_messages = info.kind == PortKind::atom &&
                                      lilv_nodes_contains(designations, nodes.lv2_control);
                lilv_nodes_free(designations);
            }
        if (info.kind == PortKind::atom && info.is_input() &&
            lilv_port_supports_event(plugin, port, nodes.patch_message))
            info.patch_messages = true;
        info.toggled = lilv_port_has_property(plugin, port, nodes.lv2_toggled);
        info.integer = lilv_port_has_property(plugin, port, nodes.lv2_integer);
        info.enumeration = lilv_port_has_property(plugin, port, nodes.lv2_enumeration);

        LilvNode* default_node = nullptr;
        LilvNode* minimum_node = nullptr;
        LilvNode* maximum_node = nullptr;
        lilv_port_get_range(plugin, port, &default_node, &minimum_node, &maximum_node);
        info.minimum = number(minimum_node, 0.0f);
        info.maximum = number(maximum_node, 1.0f);
        info.default_value = number(default_node, info.minimum);
        lilv_node_free(default_node);
        lilv_node_free(minimum_node);
        lilv_node_free(maximum_node);
        if (info.maximum < info.minimum)
            std::swap(info.minimum, info.maximum);
        info.default_value = std::clamp(info.default_value, info.minimum, info.maximum);

        if (LilvScalePoints* points = lilv_port_get_scale_points(plugin, port)) {
            LILV_FOREACH(scale_points, p, points) {
                const LilvScalePoint* point = lilv_scale_points_get(points, p);
                info.scale_points.push_back({number(lilv_scale_point_get_value(point), 0.0f),
                                             node_text(lilv_scale_point_get_label(point))});
            }
            lilv_scale_points_free(points);
            std::sort(info.scale_points.begin(), info.scale_points.end(),
                      [](const ScalePoint& a, const ScalePoint& b) { return a.value < b.value; });
        }

        if (LilvNodes* sizes = lilv_port_get_value(plugin, port, nodes.rsz_minimum_size)) {
            if (lilv_nodes_size(sizes) > 0) {
                const LilvNode* size = lilv_nodes_get_first(sizes);
                if (lilv_node_is_int(size) && lilv_node_as_int(size) > 0)
                    info.minimum_size = static_cast<std::uint32_t>(lilv_node_as_int(size));
            }
            lilv_nodes_free(sizes);
        }
    }
    return ports;
}

} // namespace duet::host
