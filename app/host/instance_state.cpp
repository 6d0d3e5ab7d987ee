// Instance's state and presets, through lilv.
#include "host/host_error.hpp"
#include "host/instance.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <lv2/atom/atom.h>
#include <lv2/state/state.h>

namespace duet::host {
namespace {

struct StateDeleter {
    void operator()(LilvState* state) const { lilv_state_free(state); }
};
using StatePtr = std::unique_ptr<LilvState, StateDeleter>;

} // namespace

const void* Instance::get_port_value(const char* symbol, void* self, std::uint32_t* size,
                                     std::uint32_t* type) {
    auto& instance = *static_cast<Instance*>(self);
    for (const PortInfo& port : instance.ports_) {
        if (port.kind == PortKind::control && port.is_input() && !port.free_wheeling &&
            port.symbol == symbol) {
            *size = sizeof(float);
            *type = instance.atom_float_;
            return &instance.saved_values_[port.index];
        }
    }
    *size = 0;
    *type = 0;
    return nullptr;
}

void Instance::set_port_value(const char* symbol, void* self, const void* value, std::uint32_t size,
                              std::uint32_t type) {
    auto& instance = *static_cast<Instance*>(self);
    for (const PortInfo& port : instance.ports_)
        if (port.free_wheeling && port.symbol == symbol)
            return; // the host's to set, not a state's
    try {
        UridMap& urids = instance.world_.urids();
        float number = 0.0f;
        if (type == instance.atom_float_ && size == sizeof(float)) {
            std::memcpy(&number, value, sizeof number);
        } else if (type == urids.map(LV2_ATOM__Double) && size == sizeof(double)) {
            double d = 0.0;
            std::memcpy(&d, value, sizeof d);
            number = static_cast<float>(d);
        } else if ((type == urids.map(LV2_ATOM__Int) || type == urids.map(LV2_ATOM__Bool)) &&
                   size == sizeof(std::int32_t)) {
            std::int32_t i = 0;
            std::memcpy(&i, value, sizeof i);
            number = static_cast<float>(i);
        } else if (type == urids.map(LV2_ATOM__Long) && size == sizeof(std::int64_t)) {
            std::int64_t i = 0;
            std::memcpy(&i, value, sizeof i);
            number = static_cast<float>(i);
        } else {
            const char* type_uri = urids.unmap(type);
            throw StateError("the value of port '" + std::string(symbol) + "' has type <" +
                             (type_uri ? type_uri : "?") + ">, not a number");
        }
        instance.set_control(symbol, number);
    } catch (const std::exception& e) {
        if (instance.restore_problem_.empty())
            instance.restore_problem_ = e.what();
    } catch (...) {
        if (instance.restore_problem_.empty())
            instance.restore_problem_ = "unknown failure";
    }
}

std::string Instance::save_state(const std::string& uri) const {
    for (const PortInfo& port : ports_)
        if (port.kind == PortKind::control)
            saved_values_[port.index] = published_[port.index].load(std::memory_order_relaxed);
    UridMap& urids = world_.urids();
    const StatePtr state(lilv_state_new_from_instance(
        plugin_, instance_.get(), urids.map_feature(), nullptr, nullptr, nullptr, nullptr,
        &Instance::get_port_value, const_cast<Instance*>(this),
        LV2_STATE_IS_POD | LV2_STATE_IS_PORTABLE, features_->for_state()));
    if (!state)
        throw StateError("cannot save the state of LV2 plugin '" + name_ + "' <" + uri_ + ">");
    char* text = lilv_state_to_string(world_.lilv(), urids.map_feature(), urids.unmap_feature(),
                                      state.get(), uri.c_str(), nullptr);
    if (text == nullptr)
        throw StateError("cannot write the state of LV2 plugin '" + name_ + "' <" + uri_ +
                         "> as Turtle");
    std::string turtle(text);
    lilv_free(text);
    return turtle;
}

namespace {

StatePtr parsed_state(World& world, const std::string& plugin_name, const std::string& turtle) {
    StatePtr state(
        lilv_state_new_from_string(world.lilv(), world.urids().map_feature(), turtle.c_str()));
    if (!state)
        throw StateError("cannot read a state for LV2 plugin '" + plugin_name +
                         "': the text is not a plugin state in Turtle");
    return state;
}

} // namespace

void Instance::restore_state(const std::string& turtle) {
    restore(parsed_state(world_, name_, turtle).get());
}

void Instance::restore_properties(const std::string& turtle) {
    restore(parsed_state(world_, name_, turtle).get(), false);
}

void Instance::restore(const LilvState* state, bool port_values) {
    const std::string for_plugin = node_text(lilv_state_get_plugin_uri(state));
    if (for_plugin != uri_)
        throw StateError("cannot restore a state of <" + for_plugin + "> onto LV2 plugin '" +
                         name_ + "' <" + uri_ + ">");
    const std::lock_guard instance_lock(instance_mutex_);
    restore_problem_.clear();
    {
        // The plugin's restore() is in the instantiation threading class unless it declares
        // state:threadSafeRestore; the control values go through the control queue either way.
        std::optional<Pause> pause;
        if (!thread_safe_restore_)
            pause.emplace(*this);
        const std::lock_guard work_lock(worker_.work_mutex());
        lilv_state_restore(state, instance_.get(),
                           port_values ? &Instance::set_port_value : nullptr, this, 0,
                           features_->for_state());
    }
    if (!restore_problem_.empty())
        throw StateError("restoring a state onto LV2 plugin '" + name_ + "': " + restore_problem_);
}

namespace {

/// What state_string() asks the plugin's save() for, and what restore_state_string() gives its
/// restore().
struct OneProperty {
    LV2_URID key = 0;
    LV2_URID string_type = 0;
    std::optional<std::string> value;
};

LV2_State_Status store_one(LV2_State_Handle handle, std::uint32_t key, const void* value,
                           std::size_t size, std::uint32_t type, std::uint32_t) {
    auto& wanted = *static_cast<OneProperty*>(handle);
    if (key == wanted.key && type == wanted.string_type && size > 0) {
        const auto* text = static_cast<const char*>(value);
        wanted.value = std::string(text, strnlen(text, size));
    }
    return LV2_STATE_SUCCESS;
}

const void* retrieve_one(LV2_State_Handle handle, std::uint32_t key, std::size_t* size,
                         std::uint32_t* type, std::uint32_t* flags) {
    const auto& given = *static_cast<const OneProperty*>(handle);
    if (key != given.key || !given.value)
        return nullptr;
    *size = given.value->size() + 1; // an atom:String's body holds its terminating NUL
    *type = given.string_type;
    *flags = LV2_STATE_IS_POD | LV2_STATE_IS_PORTABLE;
    return given.value->c_str();
}

} // namespace

std::optional<std::string> Instance::state_string(const std::string& property_uri) const {
    const auto* state = static_cast<const LV2_State_Interface*>(
        lilv_instance_get_extension_data(instance_.get(), LV2_STATE__interface));
    if (state == nullptr || state->save == nullptr)
        return std::nullopt;
    UridMap& urids = world_.urids();
    OneProperty wanted{urids.map(property_uri.c_str()), urids.map(LV2_ATOM__String), {}};
    state->save(lilv_instance_get_handle(instance_.get()), &store_one, &wanted,
                LV2_STATE_IS_POD | LV2_STATE_IS_PORTABLE, features_->for_state());
    return wanted.value;
}

void Instance::restore_state_string(const std::string& property_uri, const std::string& value) {
    const auto* state = static_cast<const LV2_State_Interface*>(
        lilv_instance_get_extension_data(instance_.get(), LV2_STATE__interface));
    if (state == nullptr || state->restore == nullptr)
        throw StateError("LV2 plugin '" + name_ + "' has no state to restore <" + property_uri +
                         "> into");
    UridMap& urids = world_.urids();
    const OneProperty given{urids.map(property_uri.c_str()), urids.map(LV2_ATOM__String), value};
    const std::lock_guard instance_lock(instance_mutex_);
    LV2_State_Status status = LV2_STATE_SUCCESS;
    {
        std::optional<Pause> pause;
        if (!thread_safe_restore_)
            pause.emplace(*this);
        const std::lock_guard work_lock(worker_.work_mutex());
        status = state->restore(lilv_instance_get_handle(instance_.get()), &retrieve_one,
                                const_cast<OneProperty*>(&given), 0, features_->for_state());
    }
    if (status != LV2_STATE_SUCCESS)
        throw StateError("LV2 plugin '" + name_ + "' refused <" + property_uri + "> (status " +
                         std::to_string(static_cast<int>(status)) + ")");
}

std::vector<PresetInfo> Instance::presets() const {
    const Nodes& nodes = world_.nodes();
    std::vector<PresetInfo> found;
    LilvNodes* presets = lilv_plugin_get_related(plugin_, nodes.pset_preset);
    LILV_FOREACH(nodes, i, presets) {
        const LilvNode* preset = lilv_nodes_get(presets, i);
        lilv_world_load_resource(world_.lilv(), preset);
        PresetInfo info;
        info.uri = node_text(preset);
        if (LilvNodes* labels =
                lilv_world_find_nodes(world_.lilv(), preset, nodes.rdfs_label, nullptr)) {
            if (lilv_nodes_size(labels) > 0)
                info.label = node_text(lilv_nodes_get_first(labels));
            lilv_nodes_free(labels);
        }
        if (info.label.empty())
            info.label = info.uri;
        found.push_back(std::move(info));
    }
    lilv_nodes_free(presets);
    std::sort(found.begin(), found.end(), [](const PresetInfo& a, const PresetInfo& b) {
        return a.label != b.label ? a.label < b.label : a.uri < b.uri;
    });
    return found;
}

void Instance::load_preset(const std::string& uri) {
    LilvNode* preset = lilv_new_uri(world_.lilv(), uri.c_str());
    lilv_world_load_resource(world_.lilv(), preset);
    const StatePtr state(
        lilv_state_new_from_world(world_.lilv(), world_.urids().map_feature(), preset));
    lilv_node_free(preset);
    if (!state)
        throw StateError("LV2 plugin '" + name_ + "' has no preset <" + uri + "> that loads");
    restore(state.get());
}

} // namespace duet::host
