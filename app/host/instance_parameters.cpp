// Instance's parameters (patch:writable): patch:Set messages forged on the owner's thread, carried
// to the process thread on a lock-free ring, and read back from the plugin's state.
#include "host/instance.hpp"

#include <array>
#include <cstring>
#include <type_traits>

#include <lv2/atom/forge.h>
#include <lv2/patch/patch.h>
#include <lv2/state/state.h>

namespace duet::host {

namespace {

const ParameterInfo* find_parameter(const std::vector<ParameterInfo>& parameters,
                                    const std::string& uri) {
    for (const ParameterInfo& p : parameters)
        if (p.uri == uri)
            return &p;
    return nullptr;
}

/// What parameter() asks the plugin's save() for.
struct WantedValue {
    LV2_URID key = 0;
    LV2_URID string = 0, path = 0, uri = 0, integer = 0, floating = 0, boolean = 0;
    std::optional<ParameterValue> value;
};

LV2_State_Status store_value(LV2_State_Handle handle, std::uint32_t key, const void* value,
                             std::size_t size, std::uint32_t type, std::uint32_t) {
    auto& wanted = *static_cast<WantedValue*>(handle);
    if (key != wanted.key || value == nullptr)
        return LV2_STATE_SUCCESS;
    if ((type == wanted.string || type == wanted.path || type == wanted.uri) && size > 0) {
        const auto* text = static_cast<const char*>(value);
        wanted.value = std::string(text, strnlen(text, size));
    } else if (type == wanted.integer && size == sizeof(std::int32_t)) {
        std::int32_t number = 0;
        std::memcpy(&number, value, sizeof number);
        wanted.value = number;
    } else if (type == wanted.floating && size == sizeof(float)) {
        float number = 0.0f;
        std::memcpy(&number, value, sizeof number);
        wanted.value = number;
    } else if (type == wanted.boolean && size == sizeof(std::int32_t)) {
        std::int32_t flag = 0;
        std::memcpy(&flag, value, sizeof flag);
        wanted.value = flag != 0;
    }
    return LV2_STATE_SUCCESS;
}

} // namespace

void Instance::set_parameter(const std::string& uri, const ParameterValue& value) {
    const ParameterInfo* info = find_parameter(parameters_, uri);
    if (info == nullptr)
        throw HostError("LV2 plugin '" + name_ + "' has no parameter <" + uri + "> to set");
    if (const std::optional<std::string> problem = parameter_problem(*info, value))
        throw HostError("LV2 plugin '" + name_ + "': " + *problem);
    if (!patch_port_)
        throw HostError("LV2 plugin '" + name_ + "' has no input that takes patch messages");

    UridMap& urids = world_.urids();
    // The forge writes into a buffer of the largest message; a longer text does not fit.
    std::array<std::uint8_t, kPatchMessageBytes> buffer{};
    LV2_Atom_Forge forge;
    lv2_atom_forge_init(&forge, urids.map_feature());
    lv2_atom_forge_set_buffer(&forge, buffer.data(), buffer.size());
    LV2_Atom_Forge_Frame frame;
    bool written = lv2_atom_forge_object(&forge, &frame, 0, urids.map(LV2_PATCH__Set)) != 0;
    written = written && lv2_atom_forge_key(&forge, urids.map(LV2_PATCH__property)) != 0;
    written = written && lv2_atom_forge_urid(&forge, urids.map(uri.c_str())) != 0;
    written = written && lv2_atom_forge_key(&forge, urids.map(LV2_PATCH__value)) != 0;
    std::visit(
        [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::string>) {
                const LV2_URID type = urids.map(info->range_uri.c_str());
                written = written &&
                          lv2_atom_forge_typed_string(&forge, type, v.c_str(),
                                                      static_cast<std::uint32_t>(v.size())) != 0;
            } else if constexpr (std::is_same_v<T, std::int32_t>) {
                written = written && lv2_atom_forge_int(&forge, v) != 0;
            } else if constexpr (std::is_same_v<T, float>) {
                written = written && lv2_atom_forge_float(&forge, v) != 0;
            } else {
                written = written && lv2_atom_forge_bool(&forge, v) != 0;
            }
        },
        value);
    if (!written)
        throw HostError("LV2 plugin '" + name_ + "': the value of " + info->label +
                        " is too long to send");
    lv2_atom_forge_pop(&forge, &frame);
    const auto* atom = reinterpret_cast<const LV2_Atom*>(buffer.data());
    const std::lock_guard producer(patch_producer_);
    if (!patch_messages_.push(atom, static_cast<std::uint32_t>(sizeof(LV2_Atom) + atom->size)))
        throw HostError("LV2 plugin '" + name_ +
                        "' is not taking parameter changes now (its "
                        "host has stopped running it)");
}

void Instance::append_patch_messages(LV2_Atom_Sequence* sequence, std::uint32_t capacity) noexcept {
    while (patch_messages_.next_size() >= 0) {
        const std::int64_t size = patch_messages_.pop(patch_message_.get(), kPatchMessageBytes);
        const auto* atom = reinterpret_cast<const LV2_Atom*>(patch_message_.get());
        if (size < static_cast<std::int64_t>(sizeof(LV2_Atom)) || size > kPatchMessageBytes ||
            !append_atom(sequence, capacity, 0, *atom))
            patch_dropped_.fetch_add(1, std::memory_order_relaxed);
    }
}

std::optional<ParameterValue> Instance::parameter(const std::string& uri) const {
    const auto* state = static_cast<const LV2_State_Interface*>(
        lilv_instance_get_extension_data(instance_.get(), LV2_STATE__interface));
    if (state == nullptr || state->save == nullptr)
        return std::nullopt;
    UridMap& urids = world_.urids();
    WantedValue wanted;
    wanted.key = urids.map(uri.c_str());
    wanted.string = urids.map(LV2_ATOM__String);
    wanted.path = urids.map(LV2_ATOM__Path);
    wanted.uri = urids.map(LV2_ATOM__URI);
    wanted.integer = urids.map(LV2_ATOM__Int);
    wanted.floating = urids.map(LV2_ATOM__Float);
    wanted.boolean = urids.map(LV2_ATOM__Bool);
    state->save(lilv_instance_get_handle(instance_.get()), &store_value, &wanted,
                LV2_STATE_IS_POD | LV2_STATE_IS_PORTABLE, features_->for_state());
    return wanted.value;
}

} // namespace duet::host
