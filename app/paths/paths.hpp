#pragma once

// Where Duet's programs find what they ship with: the resources (melodies, the chord model, the
// robot description) and the project's own LV2 bundles. One lookup for every program, so the same
// binary works from the build tree, from an installed prefix (a .deb puts it under /usr), and from
// anywhere the environment points at.
//
// Layouts, relative to the folder holding the executable:
//   build tree   <build>/bin/duet      resources: <source>/resources   bundles: <build>/lv2
//   installed    <prefix>/bin/duet     resources: <prefix>/share/duet  bundles: <prefix>/lib/lv2

#include <filesystem>
#include <optional>
#include <string>

namespace duet::paths {

/// What the lookup depends on, gathered once so that it can be given explicitly (tests) or read
/// from the running process (current()).
struct Context {
    std::filesystem::path executable_dir;     ///< the folder holding the running executable
    std::filesystem::path source_dir;         ///< the source tree the program was built from
    std::optional<std::string> resources_env; ///< $DUET_RESOURCES, when set and not empty
    std::optional<std::string> lv2_path_env;  ///< $LV2_PATH, when set (even empty)
    std::optional<std::string> home;          ///< $HOME, when set and not empty
    /// lilv's default search path as this build knows it (Debian's LILV_DEFAULT_LV2_PATH),
    /// colon-separated, its first entry "~/.lv2".
    std::string lilv_default_path;

    /// This process: the folder of /proc/self/exe (empty when it cannot be read), the compile-time
    /// source folder, and the environment as it is now.
    static Context current();
};

/// The folder holding the resources, first match wins:
///   1. $DUET_RESOURCES when set and not empty (taken as it is, whether it exists or not);
///   2. <executable dir>/../share/duet when that folder exists (an installed layout);
///   3. <source dir>/resources (the build tree), whether it exists or not.
/// Never throws; a missing resource is reported by whoever opens it, naming the full path.
std::filesystem::path resource_dir(const Context& context);
std::filesystem::path resource_dir();

/// resource_dir() / `relative`, e.g. resource_path("melodies/ode_to_joy.mid").
std::filesystem::path resource_path(const std::filesystem::path& relative);

/// The folder holding the project's own LV2 bundles beside the executable: <executable
/// dir>/../lv2 (build tree) or <executable dir>/../<DUET_LV2_INSTALL_DIR> (installed), the first
/// that holds accompanist.lv2/manifest.ttl; nullopt when neither does.
std::optional<std::filesystem::path> own_lv2_dir(const Context& context);

/// The context's lilv_default_path with "~" expanded to its home folder; without one, the entries
/// under "~" are left out (lilv could not expand them either).
std::string default_lv2_path(const Context& context);

/// The LV2 search path for the plugin host (host::World), colon-separated:
///   - nullopt when $LV2_PATH is set: lilv reads it, so the user's choice wins;
///   - else, when own_lv2_dir() finds the project's bundles, that folder followed by lilv's
///     default path (without a second copy of the same folder), so Duet loads its own plugins
///     first wherever it is built or installed, and still finds every other installed plugin;
///   - else nullopt (lilv's default path).
std::optional<std::string> lv2_path(const Context& context);
std::optional<std::string> lv2_path();

} // namespace duet::paths
