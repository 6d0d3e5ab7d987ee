#pragma once

#include "host/urid_map.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lilv/lilv.h>

namespace duet::host {

/// A plugin on offer, for an "add plugin" menu.
struct PluginInfo {
    std::string uri;
    std::string name; ///< doap:name; the URI when the plugin has none
};

/// The lilv nodes the host asks about, made once per world.
struct Nodes {
    explicit Nodes(LilvWorld* world);
    ~Nodes();
    Nodes(const Nodes&) = delete;
    Nodes& operator=(const Nodes&) = delete;

    LilvNode* lv2_audio_port;
    LilvNode* lv2_control_port;
    LilvNode* lv2_cv_port;
    LilvNode* lv2_input_port;
    LilvNode* lv2_output_port;
    LilvNode* lv2_connection_optional;
    LilvNode* lv2_toggled;
    LilvNode* lv2_integer;
    LilvNode* lv2_enumeration;
    LilvNode* lv2_designation;
    LilvNode* lv2_free_wheeling;
    LilvNode* lv2_control;
    LilvNode* atom_atom_port;
    LilvNode* atom_sequence;
    LilvNode* midi_event;
    LilvNode* time_position;
    LilvNode* patch_message;
    LilvNode* patch_writable;
    LilvNode* rdfs_range;
    LilvNode* rdfs_comment;
    LilvNode* lv2_minimum;
    LilvNode* lv2_maximum;
    LilvNode* rsz_minimum_size;
    LilvNode* pset_preset;
    LilvNode* rdfs_label;
    LilvNode* state_thread_safe_restore;
    LilvNode* state_load_default_state;
};

/// The LV2 world: every installed bundle, loaded once (lilv's default search path, or $LV2_PATH
/// when set, or the path given), and the URID map shared by all instances made from it.
///
/// Not thread-safe: lilv's world is used from one non-real-time thread (the GUI's), which also
/// makes and manages the instances. It must outlive every Instance made from it.
class World {
public:
    /// Loads all bundles from `lv2_path` (a colon-separated list of folders) or, when it is
    /// empty, from $LV2_PATH or lilv's default path.
    explicit World(const std::optional<std::string>& lv2_path = std::nullopt);
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    /// Every plugin lilv found, sorted by name.
    std::vector<PluginInfo> plugins() const;
    /// The plugin of `uri`; throws PluginNotFound naming it and the search path.
    const LilvPlugin* plugin(const std::string& uri) const;
    /// Whether a plugin of `uri` is installed.
    bool has_plugin(const std::string& uri) const;

    /// Where lilv looked, as a readable sentence fragment (for messages).
    std::string search_path() const;

    LilvWorld* lilv() const { return world_; }
    const Nodes& nodes() const { return *nodes_; }
    UridMap& urids() { return urids_; }

private:
    const LilvPlugin* find(const std::string& uri) const;

    LilvWorld* world_;
    std::optional<std::string> lv2_path_;
    std::unique_ptr<Nodes> nodes_;
    UridMap urids_;
};

/// A lilv node's text (URI or literal), empty for null; frees nothing.
std::string node_text(const LilvNode* node);
/// Takes a node lilv returned for the caller to free: its text, then frees it.
std::string take_node_text(LilvNode* node);

} // namespace duet::host
