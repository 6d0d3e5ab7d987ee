// A plugin that cannot be hosted fails with an exception that names it, leaving nothing behind.
#include "host/host_error.hpp"
#include "jack/jack_error.hpp"
#include "jack_fixture.hpp"

#include <gmock/gmock.h>

#include <unistd.h>

namespace duet::host::test {
namespace {

using ::testing::HasSubstr;

TEST_F(HostJackTest, APluginThatIsNotInstalledIsNamed) {
    try {
        JackInstance instance(world, "urn:duet:test:host:not-installed", options());
        FAIL() << "hosted a plugin that is not installed";
    } catch (const PluginNotFound& error) {
        EXPECT_THAT(error.what(), HasSubstr("<urn:duet:test:host:not-installed>"));
        EXPECT_THAT(error.what(), HasSubstr("not installed"));
    }
}

TEST_F(HostJackTest, APluginThatFailsToInstantiateIsNamedAndItsClientIsGone) {
    try {
        JackInstance instance(world, "urn:duet:test:host:no-descriptor", options());
        FAIL() << "instantiated a plugin whose binary has no descriptor for it";
    } catch (const InstantiationError& error) {
        EXPECT_THAT(error.what(), HasSubstr("'Duet Test No Descriptor'"));
        EXPECT_THAT(error.what(), HasSubstr("<urn:duet:test:host:no-descriptor>"));
        EXPECT_THAT(error.what(), HasSubstr("failed to instantiate"));
    }
    EXPECT_TRUE(name_is_free("Duet Test No Descriptor"));
    EXPECT_TRUE(ports_of("Duet Test No Descriptor").empty());
}

TEST_F(HostJackTest, AMissingRequiredFeatureIsNamed) {
    try {
        JackInstance instance(world, "urn:duet:test:host:needs-unobtainium", options());
        FAIL() << "instantiated a plugin that requires a feature no host has";
    } catch (const MissingFeature& error) {
        EXPECT_THAT(error.what(), HasSubstr("'Duet Test Unobtainium'"));
        EXPECT_THAT(error.what(), HasSubstr("<urn:duet:test:host:unobtainium>"));
    }
    EXPECT_TRUE(name_is_free("Duet Test Unobtainium"));
}

TEST_F(HostJackTest, AMissingRequiredOptionIsNamed) {
    try {
        JackInstance instance(world, "urn:duet:test:host:needs-an-option", options());
        FAIL() << "instantiated a plugin that requires an option no host gives";
    } catch (const MissingFeature& error) {
        EXPECT_THAT(error.what(), HasSubstr("'Duet Test Option'"));
        EXPECT_THAT(error.what(), HasSubstr("option <urn:duet:test:host:unobtainable-option>"));
    }
    EXPECT_TRUE(name_is_free("Duet Test Option"));
}

TEST_F(HostJackTest, AControlQueueThatNobodyDrainsReportsItselfFull) {
    InstanceOptions small = options();
    small.control_queue = 4;
    JackInstance instance(world, accompanist_uri, small);
    server.stop(); // the audio thread takes no more changes
    bool refused = false;
    for (int i = 0; i < 100 && !refused; ++i) {
        try {
            instance.set_control("tempo", 100.0f + static_cast<float>(i));
        } catch (const HostError& error) {
            refused = true;
            EXPECT_THAT(error.what(), HasSubstr("control queue is full"));
        }
    }
    EXPECT_TRUE(refused);
}

TEST(HostJackErrors, NoJackServerIsAJackErrorNamingTheServer) {
    World world;
    InstanceOptions options;
    options.server = "duet-host-test-absent-" + std::to_string(getpid());
    try {
        JackInstance instance(world, accompanist_uri, options);
        FAIL() << "hosted a plugin without a JACK server";
    } catch (const jack::JackError& error) {
        EXPECT_THAT(error.what(), HasSubstr("'Duet Accompanist'"));
        EXPECT_THAT(error.what(), HasSubstr("'" + options.server + "'"));
    }
}

} // namespace
} // namespace duet::host::test
