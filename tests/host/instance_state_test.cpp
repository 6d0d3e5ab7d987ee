// A JackInstance's state saved to a string and restored onto a fresh instance, and presets.
#include "host/host_error.hpp"
#include "jack_fixture.hpp"
#include "support/eventually.hpp"

#include <map>

#include <gmock/gmock.h>

namespace duet::host::test {
namespace {

using duet::test::eventually;
using ::testing::HasSubstr;

// Waits until the audio thread has taken every queued change and run the plugin since.
void settle(JackInstance& instance) {
    ASSERT_TRUE(eventually([&] { return instance.pending_control_changes() == 0; }));
    const std::uint64_t periods = instance.periods();
    ASSERT_TRUE(eventually([&] { return instance.periods() >= periods + 2; }));
}

const std::map<std::string, float> settings = {
    {"tempo", 133.0f}, {"model", 1.0f},      {"key", 7.0f},      {"octave", 5.0f},
    {"lead", 0.25f},   {"anticipate", 1.0f}, {"velocity", 0.0f}, {"strokes", 2.0f}};

TEST_F(HostJackTest, AStateSavedToAStringRestoresOntoAFreshInstance) {
    JackInstance original(world, accompanist_uri, options());
    for (const auto& [symbol, value] : settings)
        original.set_control(symbol, value);
    settle(original);
    const std::string state = original.save_state();
    EXPECT_THAT(state, HasSubstr("<" + std::string(accompanist_uri) + ">"));
    EXPECT_THAT(state, HasSubstr("\"tempo\""));
    EXPECT_THAT(state, HasSubstr("133"));

    JackInstance fresh(world, accompanist_uri, options());
    EXPECT_FLOAT_EQ(fresh.control("tempo"), 90.0f);
    fresh.restore_state(state);
    for (const auto& [symbol, value] : settings)
        EXPECT_FLOAT_EQ(fresh.control(symbol), value) << symbol;
    settle(fresh);
    // The plugin took the values: its tempo prior shows on its output, and its own state (the
    // properties it saves) matches the original's.
    EXPECT_FLOAT_EQ(fresh.control("tracked_tempo"), 133.0f);
    EXPECT_EQ(fresh.save_state(), state);
}

// The accompanist's own state (what it stores through state:interface: the model and the key it
// plays in) is restored into the plugin, not only the port values: a state whose saved key
// differs from its key port's value brings the saved key, which holds while the port stays put.
TEST_F(HostJackTest, ThePluginsOwnStateIsRestoredAsWellAsThePorts) {
    JackInstance original(world, accompanist_uri, options());
    original.set_control("key", 7.0f); // G
    settle(original);
    std::string state = original.save_state();
    const std::string saved_key = "<http://duet-music.org/plugins/accompanist#key> \"G\"";
    const std::size_t at = state.find(saved_key);
    ASSERT_NE(at, std::string::npos) << state;
    state.replace(at, saved_key.size(), "<http://duet-music.org/plugins/accompanist#key> \"D\"");

    JackInstance fresh(world, accompanist_uri, options());
    fresh.restore_state(state);
    settle(fresh);
    EXPECT_FLOAT_EQ(fresh.control("key"), 7.0f);
    EXPECT_THAT(fresh.save_state(),
                HasSubstr("<http://duet-music.org/plugins/accompanist#key> \"D\""));
}

TEST_F(HostJackTest, AStateOfAnotherPluginOrNoStateIsRefused) {
    JackInstance accompanist(world, accompanist_uri, options());
    JackInstance meter(world, meter_uri, options());
    const std::string meter_state = meter.save_state();
    try {
        accompanist.restore_state(meter_state);
        FAIL() << "restored the meter's state onto the accompanist";
    } catch (const StateError& error) {
        EXPECT_THAT(error.what(), HasSubstr("<" + std::string(meter_uri) + ">"));
    }
    EXPECT_THROW(accompanist.restore_state("this is not Turtle"), StateError);
    EXPECT_FLOAT_EQ(accompanist.control("tempo"), 90.0f);
}

// The project's plugins ship no presets; the host tests' bundle adds one for the accompanist.
TEST_F(HostJackTest, ListsAndLoadsAPreset) {
    JackInstance instance(world, accompanist_uri, options());
    const std::vector<PresetInfo> presets = instance.presets();
    ASSERT_EQ(presets.size(), 1u);
    EXPECT_EQ(presets[0].uri, "urn:duet:test:host:preset:slow-template");
    EXPECT_EQ(presets[0].label, "Slow template");

    instance.load_preset(presets[0].uri);
    EXPECT_FLOAT_EQ(instance.control("tempo"), 70.0f);
    EXPECT_FLOAT_EQ(instance.control("model"), 1.0f);
    EXPECT_FLOAT_EQ(instance.control("octave"), 4.0f);
    EXPECT_FLOAT_EQ(instance.control("velocity"), 80.0f); // not in the preset: unchanged
    EXPECT_TRUE(eventually([&] { return instance.control("tracked_tempo") == 70.0f; }));

    EXPECT_THROW(instance.load_preset("urn:duet:test:host:preset:none"), StateError);
}

TEST_F(HostJackTest, TheMeterHasNoPresets) {
    JackInstance meter(world, meter_uri, options());
    EXPECT_TRUE(meter.presets().empty());
}

} // namespace
} // namespace duet::host::test
