// duet::host::describe_ports on the project's plugins, against their TTL.
#include "host/port_info.hpp"
#include "host/world.hpp"

#include <gtest/gtest.h>

namespace duet::host {
namespace {

class AccompanistPorts : public ::testing::Test {
protected:
    World world;
    std::vector<PortInfo> ports =
        describe_ports(world, world.plugin("http://duet-music.org/plugins/accompanist"));

    const PortInfo& named(const std::string& symbol) {
        for (const PortInfo& port : ports)
            if (port.symbol == symbol)
                return port;
        throw std::runtime_error("no port " + symbol);
    }
};

TEST_F(AccompanistPorts, AreDescribedByIndex) {
    ASSERT_EQ(ports.size(), 27u);
    for (std::uint32_t i = 0; i < ports.size(); ++i)
        EXPECT_EQ(ports[i].index, i);
    EXPECT_EQ(ports[0].symbol, "melody_in");
    EXPECT_EQ(ports[1].symbol, "chords_out");
    EXPECT_EQ(ports[2].symbol, "cue_out");
    EXPECT_EQ(ports[21].symbol, "lstm_loaded");
    EXPECT_EQ(ports[22].symbol, "reset");
    EXPECT_TRUE(ports[22].is_input());
    EXPECT_EQ(ports[25].symbol, "pickup");
    EXPECT_TRUE(ports[25].is_input());
    // Its decisions go out as atom objects, not MIDI: no JACK port, a ring to the host.
    EXPECT_EQ(ports[26].symbol, "notify");
    EXPECT_TRUE(ports[26].is_output());
    EXPECT_EQ(ports[26].kind, PortKind::atom);
    EXPECT_FALSE(ports[26].midi);
}

TEST_F(AccompanistPorts, MidiSequencesAreAtomPortsThatSupportMidi) {
    const PortInfo& in = named("melody_in");
    EXPECT_EQ(in.kind, PortKind::atom);
    EXPECT_TRUE(in.is_input());
    EXPECT_TRUE(in.midi);
    EXPECT_EQ(in.name, "Melody in");
    const PortInfo& out = named("chords_out");
    EXPECT_EQ(out.kind, PortKind::atom);
    EXPECT_TRUE(out.is_output());
    EXPECT_TRUE(out.midi);
}

TEST_F(AccompanistPorts, ControlsCarryTheirRangesDefaultsAndProperties) {
    const PortInfo& tempo = named("tempo");
    EXPECT_EQ(tempo.kind, PortKind::control);
    EXPECT_TRUE(tempo.is_input());
    EXPECT_EQ(tempo.name, "Tempo prior");
    EXPECT_FLOAT_EQ(tempo.minimum, 30.0f);
    EXPECT_FLOAT_EQ(tempo.maximum, 300.0f);
    EXPECT_FLOAT_EQ(tempo.default_value, 90.0f);
    EXPECT_FALSE(tempo.integer || tempo.toggled || tempo.enumeration);

    const PortInfo& beats = named("beats_per_bar");
    EXPECT_TRUE(beats.integer);
    EXPECT_FALSE(beats.enumeration);
    EXPECT_FLOAT_EQ(beats.default_value, 4.0f);

    EXPECT_TRUE(named("anticipate").toggled);

    const PortInfo& key = named("key");
    EXPECT_TRUE(key.integer);
    EXPECT_TRUE(key.enumeration);
    ASSERT_EQ(key.scale_points.size(), 25u);
    EXPECT_EQ(key.scale_points.front(), (ScalePoint{-1.0f, "Auto"}));
    EXPECT_EQ(key.scale_points[10], (ScalePoint{9.0f, "A"}));
    EXPECT_EQ(key.scale_points.back(), (ScalePoint{23.0f, "Bm"}));

    const PortInfo& bar = named("bar");
    EXPECT_EQ(bar.kind, PortKind::control);
    EXPECT_TRUE(bar.is_output());
    EXPECT_FLOAT_EQ(bar.maximum, 100000.0f);
}

TEST(MeterPorts, TheNotifyPortIsAnAtomPortWithoutMidi) {
    World world;
    const std::vector<PortInfo> ports =
        describe_ports(world, world.plugin("http://duet-music.org/plugins/meter"));
    bool found = false;
    for (const PortInfo& port : ports) {
        if (port.symbol == "notify") {
            found = true;
            EXPECT_EQ(port.kind, PortKind::atom);
            EXPECT_TRUE(port.is_output());
            EXPECT_FALSE(port.midi);
        }
        if (port.symbol == "human_in") {
            EXPECT_TRUE(port.midi);
            EXPECT_TRUE(port.time_position); // the host's clock comes in here
        }
        if (port.symbol == "partner_in" || port.symbol == "notify") {
            EXPECT_FALSE(port.time_position) << port.symbol;
        }
    }
    EXPECT_TRUE(found);
}

} // namespace
} // namespace duet::host
