// A JackInstance is a JACK client named after its plugin, with JACK ports named after the
// plugin's port symbols; its control inputs reach the plugin and its outputs come back.
#include "jack_fixture.hpp"
#include "support/eventually.hpp"

#include <cstring>
#include <vector>

#include <gmock/gmock.h>

#include <lv2/atom/atom.h>

namespace duet::host::test {
namespace {

using duet::test::eventually;

TEST_F(HostJackTest, TheClientAndItsPortsAreNamedAfterThePlugin) {
    JackInstance instance(world, accompanist_uri, options());
    EXPECT_EQ(instance.client_name(), "Duet Accompanist");
    EXPECT_EQ(instance.name(), "Duet Accompanist");
    EXPECT_EQ(ports_of("Duet Accompanist"),
              (std::set<std::string>{"Duet Accompanist:melody_in", "Duet Accompanist:chords_out",
                                     "Duet Accompanist:cue_out"}));
    EXPECT_EQ(instance.jack_port_name("melody_in"), "Duet Accompanist:melody_in");

    jack_port_t* in = jack_port_by_name(observer.handle(), "Duet Accompanist:melody_in");
    jack_port_t* out = jack_port_by_name(observer.handle(), "Duet Accompanist:chords_out");
    ASSERT_NE(in, nullptr);
    ASSERT_NE(out, nullptr);
    EXPECT_STREQ(jack_port_type(in), JACK_DEFAULT_MIDI_TYPE);
    EXPECT_STREQ(jack_port_type(out), JACK_DEFAULT_MIDI_TYPE);
    EXPECT_TRUE(jack_port_flags(in) & JackPortIsInput);
    EXPECT_TRUE(jack_port_flags(out) & JackPortIsOutput);
    EXPECT_THROW(instance.jack_port_name("tempo"), HostError); // a control port: no JACK port

    EXPECT_EQ(instance.block_length(), server.period());
    EXPECT_TRUE(eventually([&] { return instance.periods() > 2; }));
    // The plugin found its bundle (the LSTM model file in it).
    EXPECT_TRUE(eventually([&] { return instance.control("lstm_loaded") == 1.0f; }));
}

TEST_F(HostJackTest, OnlyMidiAtomPortsBecomeJackPorts) {
    JackInstance meter(world, meter_uri, options());
    EXPECT_EQ(meter.client_name(), "Duet Meter");
    EXPECT_EQ(ports_of("Duet Meter"),
              (std::set<std::string>{"Duet Meter:human_in", "Duet Meter:partner_in",
                                     "Duet Meter:piano_in"}));
}

// The meter's notify port has no JACK port: what it writes reaches this thread over the ring,
// stamped on the host's clock. Its first message is the meter:Reset of a new take, in its first
// period.
TEST_F(HostJackTest, AnAtomOutputWithoutAJackPortReachesTheOwnersThread) {
    JackInstance meter(world, meter_uri, options());
    std::vector<PortAtomEvent> events;
    ASSERT_TRUE(eventually([&] {
        for (PortAtomEvent& e : meter.drain_atom_outputs())
            events.push_back(std::move(e));
        return !events.empty();
    }));
    EXPECT_EQ(events.front().port, meter.port("notify").index);
    EXPECT_EQ(events.front().event.type, world.urids().map(LV2_ATOM__Object));
    ASSERT_GE(events.front().event.body.size(), sizeof(LV2_Atom_Object_Body));
    LV2_Atom_Object_Body object{};
    std::memcpy(&object, events.front().event.body.data(), sizeof object);
    EXPECT_EQ(object.otype, world.urids().map("http://duet-music.org/plugins/meter#Reset"));
    EXPECT_GE(events.front().event.frame, 0);
    EXPECT_EQ(meter.atom_outputs_dropped(), 0u);
    EXPECT_EQ(meter.non_midi_output_events(), 0u) << "notify is no MIDI port";
}

TEST_F(HostJackTest, TwoInstancesOfOnePluginAreTwoClients) {
    JackInstance first(world, accompanist_uri, options());
    JackInstance second(world, accompanist_uri, options());
    EXPECT_NE(first.client_name(), second.client_name());
    EXPECT_THAT(second.client_name(), ::testing::StartsWith("Duet Accompanist"));
    EXPECT_EQ(ports_of(second.client_name()).size(), 3u);
}

TEST_F(HostJackTest, AClientNameCanBeChosen) {
    InstanceOptions chosen = options();
    chosen.client_name = server.client_name("accompanist");
    JackInstance instance(world, accompanist_uri, chosen);
    EXPECT_EQ(instance.client_name(), chosen.client_name);
    EXPECT_EQ(ports_of(chosen.client_name).size(), 3u);
}

// The accompanist reports its tempo prior on tracked_tempo while no phrase runs: a value set
// from this thread goes through the control queue into the plugin, and its output comes back.
TEST_F(HostJackTest, AControlChangeReachesThePluginAndItsOutputComesBack) {
    JackInstance instance(world, accompanist_uri, options());
    EXPECT_FLOAT_EQ(instance.control("tempo"), 90.0f); // the default
    ASSERT_TRUE(eventually([&] { return instance.control("tracked_tempo") == 90.0f; }));

    instance.set_control("tempo", 150.0f);
    EXPECT_FLOAT_EQ(instance.control("tempo"), 150.0f);
    EXPECT_TRUE(eventually([&] { return instance.control("tracked_tempo") == 150.0f; }))
        << instance.control("tracked_tempo");
    EXPECT_EQ(instance.pending_control_changes(), 0u);

    EXPECT_THROW(instance.set_control("tracked_tempo", 1.0f), HostError); // an output
    EXPECT_THROW(instance.set_control("melody_in", 1.0f), HostError);     // not a control
    EXPECT_THROW(instance.set_control("no_such_port", 1.0f), HostError);
}

// The meter rebuilds its analyser on its worker when its grid settings change, and asks again
// only once the answer has come back to its audio thread: two changes, two requests worked.
TEST_F(HostJackTest, RunsThePluginsWorkerAndDeliversItsResponses) {
    JackInstance meter(world, meter_uri, options());
    ASSERT_TRUE(eventually([&] { return meter.periods() > 2; }));
    EXPECT_EQ(meter.work_done(), 0u);
    meter.set_control("tempo", 100.0f);
    ASSERT_TRUE(eventually([&] { return meter.work_done() == 1u; }));
    meter.set_control("tempo", 110.0f);
    EXPECT_TRUE(eventually([&] { return meter.work_done() == 2u; }));
    EXPECT_EQ(meter.work_refused(), 0u);
}

// JACK's buffer size changes under a running instance: the plugin is deactivated, told the new
// block length and activated again, and goes on running.
TEST_F(HostJackTest, FollowsABufferSizeChange) {
    JackInstance instance(world, accompanist_uri, options());
    ASSERT_TRUE(eventually([&] { return instance.periods() > 2; }));
    if (jack_set_buffer_size(observer.handle(), 512) != 0)
        GTEST_SKIP() << "this jackd's dummy backend does not change its buffer size";
    ASSERT_TRUE(eventually([&] { return instance.block_length() == 512u; }));
    const std::uint64_t before = instance.periods();
    instance.set_control("tempo", 110.0f);
    EXPECT_TRUE(eventually([&] { return instance.control("tracked_tempo") == 110.0f; }));
    EXPECT_GT(instance.periods(), before);
}

} // namespace
} // namespace duet::host::test
