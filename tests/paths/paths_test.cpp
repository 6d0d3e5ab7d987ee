// duet::paths: the order in which the resources and the project's own LV2 bundles are looked up,
// over scratch build-tree and installed layouts, and over this process and its environment.
#include "paths/paths.hpp"
#include "support/paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace duet {
namespace {

namespace fs = std::filesystem;

/// Sets (or unsets, with nullopt) an environment variable for the scope, restoring it after.
class EnvironmentVariable {
public:
    EnvironmentVariable(const char* name, const std::optional<std::string>& value) : name_(name) {
        if (const char* old = std::getenv(name))
            old_ = old;
        if (value)
            setenv(name, value->c_str(), 1);
        else
            unsetenv(name);
    }
    ~EnvironmentVariable() {
        if (old_)
            setenv(name_, old_->c_str(), 1);
        else
            unsetenv(name_);
    }
    EnvironmentVariable(const EnvironmentVariable&) = delete;
    EnvironmentVariable& operator=(const EnvironmentVariable&) = delete;

private:
    const char* name_;
    std::optional<std::string> old_;
};

class PathsTest : public testing::Test {
protected:
    void SetUp() override {
        const auto* info = testing::UnitTest::GetInstance()->current_test_info();
        root = test::binary_dir() / "paths_test" / info->name();
        fs::remove_all(root);
        fs::create_directories(root);
    }

    /// An empty file at root/`relative`, its folders made.
    void touch(const fs::path& relative) const {
        fs::create_directories((root / relative).parent_path());
        std::ofstream(root / relative).put('\n');
    }

    /// A context with nothing from the environment: the executable in root/`bin`, the source
    /// tree at root/src.
    paths::Context context(const fs::path& bin) const {
        paths::Context c;
        c.executable_dir = root / bin;
        c.source_dir = root / "src";
        c.home = "/home/pianist";
        c.lilv_default_path = "~/.lv2:/usr/lib/lv2:/usr/local/lib/lv2";
        return c;
    }

    fs::path root;
};

TEST_F(PathsTest, DuetResourcesWinsOverAnInstalledLayout) {
    fs::create_directories(root / "usr/share/duet");
    auto c = context("usr/bin");
    c.resources_env = "/somewhere/else";
    EXPECT_EQ(paths::resource_dir(c), fs::path("/somewhere/else"));
}

TEST_F(PathsTest, AnInstalledLayoutWinsOverTheSourceTree) {
    fs::create_directories(root / "usr/share/duet");
    fs::create_directories(root / "src/resources");
    EXPECT_EQ(paths::resource_dir(context("usr/bin")), root / "usr/share/duet");
}

TEST_F(PathsTest, WithoutAnInstalledLayoutTheSourceTreesResources) {
    fs::create_directories(root / "build/bin");
    EXPECT_EQ(paths::resource_dir(context("build/bin")), root / "src/resources");
}

TEST_F(PathsTest, AnUnknownExecutableFolderFallsBackToTheSourceTree) {
    auto c = context("");
    c.executable_dir.clear();
    EXPECT_EQ(paths::resource_dir(c), root / "src/resources");
}

TEST_F(PathsTest, ABuildTreesBundlesComeFirstThenLilvsDefaultPath) {
    touch("build/lv2/accompanist.lv2/manifest.ttl");
    const auto c = context("build/bin");
    EXPECT_EQ(paths::own_lv2_dir(c), root / "build/lv2");
    EXPECT_EQ(paths::lv2_path(c), (root / "build/lv2").string() +
                                      ":/home/pianist/.lv2:/usr/lib/lv2:/usr/local/lib/lv2");
}

TEST_F(PathsTest, AnInstalledPrefixsBundlesComeFirst) {
    touch(fs::path("usr") / DUET_TEST_LV2_INSTALL_DIR / "accompanist.lv2/manifest.ttl");
    const auto c = context("usr/bin");
    const fs::path own = root / "usr" / DUET_TEST_LV2_INSTALL_DIR;
    EXPECT_EQ(paths::own_lv2_dir(c), own);
    EXPECT_EQ(paths::lv2_path(c),
              own.string() + ":/home/pianist/.lv2:/usr/lib/lv2:/usr/local/lib/lv2");
}

TEST_F(PathsTest, LV2PathSetLeavesTheChoiceToLilvEvenWhenEmpty) {
    touch("build/lv2/accompanist.lv2/manifest.ttl");
    auto c = context("build/bin");
    c.lv2_path_env = "/my/plugins";
    EXPECT_EQ(paths::lv2_path(c), std::nullopt);
    c.lv2_path_env = "";
    EXPECT_EQ(paths::lv2_path(c), std::nullopt);
}

TEST_F(PathsTest, WithoutTheProjectsBundlesLilvsDefaultPath) {
    // A folder of that name without Duet's accompanist in it is not Duet's.
    touch("build/lv2/other.lv2/manifest.ttl");
    fs::create_directories(root / "build/lv2/accompanist.lv2");
    const auto c = context("build/bin");
    EXPECT_EQ(paths::own_lv2_dir(c), std::nullopt);
    EXPECT_EQ(paths::lv2_path(c), std::nullopt);
}

TEST_F(PathsTest, TheDefaultPathExpandsTheHomeFolderAndDropsItWithoutOne) {
    auto c = context("build/bin");
    c.lilv_default_path = "~/.lv2:~:/usr/lib/lv2::/usr/local/lib/lv2";
    EXPECT_EQ(paths::default_lv2_path(c),
              "/home/pianist/.lv2:/home/pianist:/usr/lib/lv2:/usr/local/lib/lv2");
    c.home.reset();
    EXPECT_EQ(paths::default_lv2_path(c), "/usr/lib/lv2:/usr/local/lib/lv2");
}

TEST_F(PathsTest, WithoutAHomeFolderTheOwnBundlesAndTheSystemFolders) {
    touch("build/lv2/accompanist.lv2/manifest.ttl");
    auto c = context("build/bin");
    c.home.reset();
    EXPECT_EQ(paths::lv2_path(c),
              (root / "build/lv2").string() + ":/usr/lib/lv2:/usr/local/lib/lv2");
}

TEST_F(PathsTest, AnOwnFolderThatIsADefaultOneIsListedOnlyFirst) {
    // Installed under /usr, Duet's bundles are in /usr/lib/lv2, which lilv searches anyway.
    touch(fs::path("usr") / DUET_TEST_LV2_INSTALL_DIR / "accompanist.lv2/manifest.ttl");
    auto c = context("usr/bin");
    const fs::path own = root / "usr" / DUET_TEST_LV2_INSTALL_DIR;
    c.lilv_default_path = "~/.lv2:" + own.string() + "/:/usr/local/lib/lv2";
    EXPECT_EQ(paths::lv2_path(c), own.string() + ":/home/pianist/.lv2:/usr/local/lib/lv2");
}

TEST(PathsDefaults, LilvsDefaultPathAsDebianBuildsIt) {
    const paths::Context c = paths::Context::current();
    EXPECT_EQ(c.lilv_default_path.rfind("~/.lv2:", 0), 0u) << c.lilv_default_path;
    const std::string path = ":" + c.lilv_default_path + ":";
    EXPECT_NE(path.find(":/usr/lib/lv2:"), std::string::npos) << c.lilv_default_path;
    EXPECT_NE(path.find(":/usr/local/lib/lv2:"), std::string::npos) << c.lilv_default_path;
}

// This process: the test executable is in the build tree, which has no share/duet beside it.
TEST(PathsOfThisProcess, TheExecutableFolderIsThisTestsFolder) {
    const paths::Context c = paths::Context::current();
    EXPECT_EQ(fs::canonical(c.executable_dir), fs::canonical(DUET_TEST_EXE_DIR));
    EXPECT_EQ(c.source_dir, test::source_dir());
}

TEST(PathsOfThisProcess, DuetResourcesIsTakenAsItIs) {
    const EnvironmentVariable resources("DUET_RESOURCES", "/opt/duet-resources");
    EXPECT_EQ(paths::resource_dir(), fs::path("/opt/duet-resources"));
    EXPECT_EQ(paths::resource_path("melodies/ode_to_joy.mid"),
              fs::path("/opt/duet-resources/melodies/ode_to_joy.mid"));
}

TEST(PathsOfThisProcess, UnsetOrEmptyDuetResourcesMeansTheSourceTree) {
    ASSERT_FALSE(fs::exists(fs::path(DUET_TEST_EXE_DIR) / "../share/duet"));
    for (const std::optional<std::string>& value :
         {std::optional<std::string>(), std::optional<std::string>("")}) {
        const EnvironmentVariable resources("DUET_RESOURCES", value);
        EXPECT_EQ(paths::resource_dir(), test::source_dir() / "resources");
        EXPECT_TRUE(fs::is_regular_file(paths::resource_path("melodies/ode_to_joy.mid")));
    }
}

TEST(PathsOfThisProcess, LV2PathInTheEnvironmentMeansNoPathOfOurOwn) {
    const EnvironmentVariable lv2("LV2_PATH", "/my/plugins");
    EXPECT_EQ(paths::lv2_path(), std::nullopt);
}

} // namespace
} // namespace duet
