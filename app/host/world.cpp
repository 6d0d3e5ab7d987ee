#include "host/world.hpp"

#include "host/host_error.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <lv2/atom/atom.h>
#include <lv2/core/lv2.h>
#include <lv2/midi/midi.h>
#include <lv2/patch/patch.h>
#include <lv2/presets/presets.h>
#include <lv2/resize-port/resize-port.h>
#include <lv2/state/state.h>
#include <lv2/time/time.h>

namespace duet::host {

Nodes::Nodes(LilvWorld* world)
    : lv2_audio_port(lilv_new_uri(world, LV2_CORE__AudioPort)),
      lv2_control_port(lilv_new_uri(world, LV2_CORE__ControlPort)),
      lv2_cv_port(lilv_new_uri(world, LV2_CORE__CVPort)),
      lv2_input_port(lilv_new_uri(world, LV2_CORE__InputPort)),
      lv2_output_port(lilv_new_uri(world, LV2_CORE__OutputPort)),
      lv2_connection_optional(lilv_new_uri(world, LV2_CORE__connectionOptional)),
      lv2_toggled(lilv_new_uri(world, LV2_CORE__toggled)),
      lv2_integer(lilv_new_uri(world, LV2_CORE__integer)),
      lv2_enumeration(lilv_new_uri(world, LV2_CORE__enumeration)),
      lv2_designation(lilv_new_uri(world, LV2_CORE__designation)),
      lv2_free_wheeling(lilv_new_uri(world, LV2_CORE__freeWheeling)),
      lv2_control(lilv_new_uri(world, LV2_CORE__control)),
      atom_atom_port(lilv_new_uri(world, LV2_ATOM__AtomPort)),
      atom_sequence(lilv_new_uri(world, LV2_ATOM__Sequence)),
      midi_event(lilv_new_uri(world, LV2_MIDI__MidiEvent)),
      time_position(lilv_new_uri(world, LV2_TIME__Position)),
      patch_message(lilv_new_uri(world, LV2_PATCH__Message)),
      patch_writable(lilv_new_uri(world, LV2_PATCH__writable)),
      rdfs_range(lilv_new_uri(world, "http://www.w3.org/2000/01/rdf-schema#range")),
      rdfs_comment(lilv_new_uri(world, "http://www.w3.org/2000/01/rdf-schema#comment")),
      lv2_minimum(lilv_new_uri(world, LV2_CORE__minimum)),
      lv2_maximum(lilv_new_uri(world, LV2_CORE__maximum)),
      rsz_minimum_size(lilv_new_uri(world, LV2_RESIZE_PORT__minimumSize)),
      pset_preset(lilv_new_uri(world, LV2_PRESETS__Preset)),
      rdfs_label(lilv_new_uri(world, "http://www.w3.org/2000/01/rdf-schema#label")),
      state_thread_safe_restore(lilv_new_uri(world, LV2_STATE__threadSafeRestore)),
      state_load_default_state(lilv_new_uri(world, LV2_STATE__loadDefaultState)) {}

Nodes::~Nodes() {
    for (LilvNode* node : {lv2_audio_port,
                           lv2_control_port,
                           lv2_cv_port,
                           lv2_input_port,
                           lv2_output_port,
                           lv2_connection_optional,
                           lv2_toggled,
                           lv2_integer,
                           lv2_enumeration,
                           lv2_designation,
                           lv2_free_wheeling,
                           lv2_control,
                           atom_atom_port,
                           atom_sequence,
                           midi_event,
                           time_position,
                           patch_message,
                           patch_writable,
                           rdfs_range,
                           rdfs_comment,
                           lv2_minimum,
                           lv2_maximum,
                           rsz_minimum_size,
                           pset_preset,
                           rdfs_label,
                           state_thread_safe_restore,
                           state_load_default_state})
        lilv_node_free(node);
}

std::string node_text(const LilvNode* node) {
    if (node == nullptr)
        return {};
    const char* text = lilv_node_as_string(node);
    return text == nullptr ? std::string() : std::string(text);
}

std::string take_node_text(LilvNode* node) {
    std::string text = node_text(node);
    lilv_node_free(node);
    return text;
}

namespace {

/// `path` (folders separated by ':') with each relative folder made absolute from the working
/// directory: lilv takes the folders for file URIs and crashes on a relative one ("attempt to map
/// invalid URI", lilv 0.24).
std::string absolute_folders(const std::string& path) {
    std::string joined;
    std::size_t start = 0;
    while (start <= path.size()) {
        const std::size_t colon = std::min(path.find(':', start), path.size());
        std::string folder = path.substr(start, colon - start);
        start = colon + 1;
        if (folder.empty())
            continue;
        if (folder.front() != '/' && folder.front() != '~') {
            std::error_code error;
            const std::filesystem::path absolute = std::filesystem::absolute(folder, error);
            if (!error)
                folder = absolute.lexically_normal().string();
        }
        joined += (joined.empty() ? "" : ":") + folder;
    }
    return joined;
}

} // namespace

World::World(const std::optional<std::string>& lv2_path)
    : world_(lilv_world_new()), lv2_path_(lv2_path) {
    if (world_ == nullptr)
        throw HostError("cannot create the LV2 world (lilv_world_new failed)");
    // The folders asked for, or $LV2_PATH as lilv would take it, made absolute.
    const char* environment = std::getenv("LV2_PATH");
    std::string folders = lv2_path_ ? *lv2_path_ : std::string();
    if (folders.empty() && environment != nullptr)
        folders = environment;
    if (!folders.empty()) {
        LilvNode* path = lilv_new_string(world_, absolute_folders(folders).c_str());
        lilv_world_set_option(world_, LILV_OPTION_LV2_PATH, path);
        lilv_node_free(path);
    }
    lilv_world_load_all(world_);
    try {
        nodes_ = std::make_unique<Nodes>(world_);
    } catch (...) {
        lilv_world_free(world_);
        throw;
    }
}

World::~World() {
    nodes_.reset();
    lilv_world_free(world_);
}

std::string World::search_path() const {
    if (lv2_path_ && !lv2_path_->empty())
        return "LV2 path '" + *lv2_path_ + "'";
    if (const char* env = std::getenv("LV2_PATH"); env != nullptr && *env != '\0')
        return "LV2_PATH='" + std::string(env) + "'";
    return "lilv's default LV2 path (LV2_PATH is not set)";
}

std::vector<PluginInfo> World::plugins() const {
    std::vector<PluginInfo> found;
    const LilvPlugins* all = lilv_world_get_all_plugins(world_);
    LILV_FOREACH(plugins, i, all) {
        const LilvPlugin* plugin = lilv_plugins_get(all, i);
        PluginInfo info;
        info.uri = node_text(lilv_plugin_get_uri(plugin));
        info.name = take_node_text(lilv_plugin_get_name(plugin));
        if (info.name.empty())
            info.name = info.uri;
        found.push_back(std::move(info));
    }
    std::sort(found.begin(), found.end(), [](const PluginInfo& a, const PluginInfo& b) {
        return a.name != b.name ? a.name < b.name : a.uri < b.uri;
    });
    return found;
}

const LilvPlugin* World::find(const std::string& uri) const {
    LilvNode* node = lilv_new_uri(world_, uri.c_str());
    if (node == nullptr)
        return nullptr;
    const LilvPlugin* plugin = lilv_plugins_get_by_uri(lilv_world_get_all_plugins(world_), node);
    lilv_node_free(node);
    return plugin;
}

bool World::has_plugin(const std::string& uri) const {
    return find(uri) != nullptr;
}

const LilvPlugin* World::plugin(const std::string& uri) const {
    if (const LilvPlugin* plugin = find(uri))
        return plugin;
    throw PluginNotFound("LV2 plugin <" + uri + "> is not installed: no bundle on " +
                         search_path() + " describes it");
}

} // namespace duet::host
