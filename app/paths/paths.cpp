#include "paths/paths.hpp"

#include <cstdlib>
#include <sstream>
#include <system_error>

namespace duet::paths {
namespace {

std::optional<std::string> environment(const char* name, bool allow_empty) {
    const char* value = std::getenv(name);
    if (value == nullptr || (!allow_empty && *value == '\0'))
        return std::nullopt;
    return std::string(value);
}

bool folder_exists(const std::filesystem::path& p) {
    std::error_code ignored;
    return std::filesystem::is_directory(p, ignored);
}

bool file_exists(const std::filesystem::path& p) {
    std::error_code ignored;
    return std::filesystem::is_regular_file(p, ignored);
}

// `relative` taken from `base`, normalised ("a/bin/../share" -> "a/share"); an absolute `relative`
// stands alone.
std::filesystem::path beside(const std::filesystem::path& base,
                             const std::filesystem::path& relative) {
    return (base / relative).lexically_normal();
}

// A folder as a search-path entry: normalised, without a trailing separator.
std::string entry_text(const std::filesystem::path& p) {
    std::string text = p.lexically_normal().string();
    while (text.size() > 1 && text.back() == '/')
        text.pop_back();
    return text;
}

} // namespace

Context Context::current() {
    Context c;
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error)
        c.executable_dir = exe.parent_path();
    c.source_dir = DUET_SOURCE_DIR;
    c.resources_env = environment("DUET_RESOURCES", false);
    c.lv2_path_env = environment("LV2_PATH", true);
    c.home = environment("HOME", false);
    c.lilv_default_path = DUET_LV2_DEFAULT_PATH;
    return c;
}

std::filesystem::path resource_dir(const Context& context) {
    if (context.resources_env)
        return *context.resources_env;
    if (!context.executable_dir.empty()) {
        const std::filesystem::path installed = beside(context.executable_dir, "../share/duet");
        if (folder_exists(installed))
            return installed;
    }
    return context.source_dir / "resources";
}

std::filesystem::path resource_dir() {
    return resource_dir(Context::current());
}

std::filesystem::path resource_path(const std::filesystem::path& relative) {
    return resource_dir() / relative;
}

std::optional<std::filesystem::path> own_lv2_dir(const Context& context) {
    if (context.executable_dir.empty())
        return std::nullopt;
    for (const char* relative : {DUET_LV2_BUILD_RELATIVE, DUET_LV2_INSTALLED_RELATIVE}) {
        const std::filesystem::path dir = beside(context.executable_dir, relative);
        if (file_exists(dir / "accompanist.lv2" / "manifest.ttl"))
            return dir;
    }
    return std::nullopt;
}

std::string default_lv2_path(const Context& context) {
    const std::optional<std::string>& home = context.home;
    std::istringstream entries(context.lilv_default_path);
    std::string result;
    for (std::string entry; std::getline(entries, entry, ':');) {
        if (entry.empty())
            continue;
        if (entry == "~" || entry.starts_with("~/")) {
            if (!home)
                continue;
            entry = *home + entry.substr(1);
        }
        if (!result.empty())
            result += ':';
        result += entry;
    }
    return result;
}

std::optional<std::string> lv2_path(const Context& context) {
    if (context.lv2_path_env)
        return std::nullopt;
    const std::optional<std::filesystem::path> own = own_lv2_dir(context);
    if (!own)
        return std::nullopt;
    const std::string first = entry_text(*own);
    std::string result = first;
    std::istringstream defaults(default_lv2_path(context));
    for (std::string entry; std::getline(defaults, entry, ':');)
        if (entry_text(entry) != first)
            result += ':' + entry;
    return result;
}

std::optional<std::string> lv2_path() {
    return lv2_path(Context::current());
}

} // namespace duet::paths
