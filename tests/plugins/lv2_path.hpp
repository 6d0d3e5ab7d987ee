#pragma once

#include "support/paths.hpp"

#include <cstdlib>
#include <optional>
#include <string>

namespace duet::test {

/// Where the plugin tests' host::World looks for bundles: `chosen` when given, else $LV2_PATH,
/// which is set to the build tree's lv2/ folder when it is empty.
inline std::optional<std::string> lv2_path(const std::string& chosen = {}) {
    if (!chosen.empty())
        return chosen;
    if (const char* path = std::getenv("LV2_PATH"); path == nullptr || *path == '\0')
        setenv("LV2_PATH", (binary_dir() / "lv2").c_str(), 1);
    return std::nullopt;
}

} // namespace duet::test
