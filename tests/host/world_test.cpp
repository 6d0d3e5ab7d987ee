// duet::host::World over the build tree's bundles and the host tests' own bundle (LV2_PATH).
#include "host/host_error.hpp"
#include "host/world.hpp"
#include "support/paths.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace duet::host {
namespace {

using ::testing::HasSubstr;

constexpr const char* accompanist = "http://duet-music.org/plugins/accompanist";
constexpr const char* meter = "http://duet-music.org/plugins/meter";

bool lists(const std::vector<PluginInfo>& plugins, const std::string& uri,
           const std::string& name) {
    return std::any_of(plugins.begin(), plugins.end(),
                       [&](const PluginInfo& p) { return p.uri == uri && p.name == name; });
}

TEST(HostWorld, ListsTheProjectsPluginsByNameFromLv2Path) {
    const World world;
    const std::vector<PluginInfo> plugins = world.plugins();
    EXPECT_TRUE(lists(plugins, accompanist, "Duet Accompanist"));
    EXPECT_TRUE(lists(plugins, meter, "Duet Meter"));
    EXPECT_TRUE(lists(plugins, "urn:duet:test:host:no-descriptor", "Duet Test No Descriptor"));
    EXPECT_TRUE(
        std::is_sorted(plugins.begin(), plugins.end(),
                       [](const PluginInfo& a, const PluginInfo& b) { return a.name < b.name; }));
}

TEST(HostWorld, FindsAPluginByUri) {
    const World world;
    const LilvPlugin* plugin = world.plugin(accompanist);
    ASSERT_NE(plugin, nullptr);
    EXPECT_EQ(node_text(lilv_plugin_get_uri(plugin)), accompanist);
    EXPECT_TRUE(world.has_plugin(meter));
}

TEST(HostWorld, NamesTheUriAndThePathOfAPluginThatIsNotInstalled) {
    const World world;
    EXPECT_FALSE(world.has_plugin("urn:duet:test:host:not-installed"));
    try {
        world.plugin("urn:duet:test:host:not-installed");
        FAIL() << "found a plugin that is not installed";
    } catch (const PluginNotFound& error) {
        EXPECT_THAT(error.what(), HasSubstr("<urn:duet:test:host:not-installed>"));
        EXPECT_THAT(error.what(), HasSubstr("LV2_PATH="));
    }
}

TEST(HostWorld, LooksOnlyWhereItIsToldWhenGivenAPath) {
    const World world((test::binary_dir() / "tests" / "host" / "lv2").string());
    EXPECT_TRUE(world.has_plugin("urn:duet:test:host:needs-unobtainium"));
    EXPECT_FALSE(world.has_plugin(accompanist));
    try {
        world.plugin(accompanist);
        FAIL();
    } catch (const PluginNotFound& error) {
        EXPECT_THAT(error.what(), HasSubstr("tests/host/lv2"));
    }
}

// A relative folder, as a user types LV2_PATH=build/lv2: taken from the working directory (lilv
// itself crashes on one).
TEST(HostWorld, TakesARelativeFolderFromTheWorkingDirectory) {
    const std::filesystem::path before = std::filesystem::current_path();
    std::filesystem::current_path(test::binary_dir() / "tests" / "host");
    bool found = false;
    try {
        const World world("./lv2::");
        found = world.has_plugin("urn:duet:test:host:needs-unobtainium");
    } catch (...) {
        std::filesystem::current_path(before);
        throw;
    }
    std::filesystem::current_path(before);
    EXPECT_TRUE(found);
}

} // namespace
} // namespace duet::host
