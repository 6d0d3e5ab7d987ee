#include "plain_instance.hpp"

#include "lv2_path.hpp"

#include <stdexcept>

#include <lv2/urid/urid.h>

namespace duet::test {

PlainInstance::PlainInstance(const std::string& uri, double sample_rate, Features features)
    : world_(lv2_path()), plugin_(world_.plugin(uri)) {
    if (features.urid_map) {
        features_.push_back({LV2_URID__map, world_.urids().map_feature()});
        features_.push_back({LV2_URID__unmap, world_.urids().unmap_feature()});
    }
    for (const LV2_Feature& feature : features_)
        pointers_.push_back(&feature);
    pointers_.push_back(nullptr);
    instance_ = lilv_plugin_instantiate(plugin_, sample_rate, pointers_.data());
}

PlainInstance::~PlainInstance() {
    if (instance_ == nullptr)
        return;
    deactivate();
    lilv_instance_free(instance_);
}

std::string PlainInstance::bundle_path() const {
    char* path = lilv_node_get_path(lilv_plugin_get_bundle_uri(plugin_), nullptr);
    std::string result = path != nullptr ? path : "";
    lilv_free(path);
    return result;
}

void PlainInstance::connect(const std::string& symbol, void* data) {
    LilvNode* name = lilv_new_string(world_.lilv(), symbol.c_str());
    const LilvPort* port = lilv_plugin_get_port_by_symbol(plugin_, name);
    lilv_node_free(name);
    if (port == nullptr || instance_ == nullptr)
        throw std::invalid_argument("PlainInstance: cannot connect port '" + symbol + "'");
    lilv_instance_connect_port(instance_, lilv_port_get_index(plugin_, port), data);
}

void PlainInstance::activate() {
    if (instance_ != nullptr && !active_)
        lilv_instance_activate(instance_);
    active_ = instance_ != nullptr;
}

void PlainInstance::deactivate() {
    if (active_)
        lilv_instance_deactivate(instance_);
    active_ = false;
}

} // namespace duet::test
