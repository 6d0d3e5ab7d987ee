#pragma once

#include "host/world.hpp"

#include <string>
#include <vector>

#include <lilv/lilv.h>
#include <lv2/core/lv2.h>

namespace duet::test {

/// A plugin instantiated by plain lilv with the features a test chooses, for what the product's
/// host cannot show, since it offers every feature it has: that a plugin refuses to instantiate
/// without one it requires, and that the allocation counter sees the plugin's own allocations
/// (its instantiate or activate, with nothing else in the window). It is never run.
class PlainInstance {
public:
    struct Features {
        bool urid_map = true; ///< urid:map and urid:unmap (the World's)
    };

    /// Instantiates plugin `uri` from the bundles on $LV2_PATH (as Lv2TestHost finds them) with
    /// `features` only; refused() when lilv_plugin_instantiate returns null.
    PlainInstance(const std::string& uri, double sample_rate, Features features);
    ~PlainInstance();
    PlainInstance(const PlainInstance&) = delete;
    PlainInstance& operator=(const PlainInstance&) = delete;

    bool refused() const { return instance_ == nullptr; }
    LilvInstance* instance() const { return instance_; }
    /// The features it was given (null-terminated).
    const LV2_Feature* const* features() const { return pointers_.data(); }
    /// The plugin's bundle folder.
    std::string bundle_path() const;

    /// Connects port `symbol` to `data`.
    void connect(const std::string& symbol, void* data);
    void activate();
    void deactivate();

private:
    host::World world_;
    const LilvPlugin* plugin_;
    std::vector<LV2_Feature> features_;
    std::vector<const LV2_Feature*> pointers_;
    LilvInstance* instance_ = nullptr;
    bool active_ = false;
};

} // namespace duet::test
