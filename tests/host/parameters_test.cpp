// A plugin's parameters (patch:writable) through the host: described from its TTL, sent as
// patch:Set on its control input when it next runs, and read back from its state. The robot's
// controller address is the case: its host name and its three ports.
#include "host/host_error.hpp"
#include "host/offline_graph.hpp"
#include "host/parameter_info.hpp"
#include "host/world.hpp"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <lv2/atom/atom.h>

namespace duet::host::parameters_test {
namespace {

using ::testing::HasSubstr;

constexpr const char* robot_uri = "http://duet-music.org/plugins/robot";
constexpr const char* meter_uri = "http://duet-music.org/plugins/meter";
const std::string robot_ns = "http://duet-music.org/plugins/robot#";

TEST(InstanceParameters, TheRobotsAddressIsDescribedFromItsTtl) {
    World world;
    OfflineGraph graph(world, 48000.0, 256);
    const Instance& robot = graph.add_plugin(robot_uri, "Duet Robot");
    const std::vector<ParameterInfo>& parameters = robot.parameters();
    ASSERT_EQ(parameters.size(), 4u);
    // By URI.
    EXPECT_EQ(parameters[0].uri, robot_ns + "dashboardPort");
    EXPECT_EQ(parameters[1].uri, robot_ns + "host");
    EXPECT_EQ(parameters[2].uri, robot_ns + "rtdePort");
    EXPECT_EQ(parameters[3].uri, robot_ns + "scriptPort");
    EXPECT_EQ(parameters[1].label, "Robot host");
    EXPECT_EQ(parameters[1].type, ParameterType::string);
    EXPECT_EQ(parameters[1].range_uri, LV2_ATOM__String);
    EXPECT_THAT(parameters[1].comment, HasSubstr("address"));
    EXPECT_EQ(parameters[1].minimum, std::nullopt);
    EXPECT_EQ(parameters[2].label, "RTDE port");
    EXPECT_EQ(parameters[2].type, ParameterType::integer);
    EXPECT_EQ(parameters[2].minimum, 1.0);
    EXPECT_EQ(parameters[2].maximum, 65535.0);
    // The meter has none.
    EXPECT_TRUE(graph.add_plugin(meter_uri, "Duet Meter").parameters().empty());
}

TEST(InstanceParameters, ASetReachesThePluginWhenItNextRunsAndReadsBackFromItsState) {
    World world;
    OfflineGraph graph(world, 48000.0, 256);
    Instance& robot = graph.add_plugin(robot_uri, "Duet Robot");
    graph.run_period();
    // The defaults, as the plugin keeps them.
    EXPECT_EQ(robot.parameter(robot_ns + "rtdePort"), ParameterValue{std::int32_t{30004}});
    const std::optional<ParameterValue> host = robot.parameter(robot_ns + "host");
    ASSERT_TRUE(host.has_value());
    ASSERT_TRUE(std::holds_alternative<std::string>(*host));

    robot.set_parameter(robot_ns + "host", std::string("ur5.lab.example"));
    robot.set_parameter(robot_ns + "rtdePort", std::int32_t{30010});
    EXPECT_TRUE(robot.parameter_changes_pending());
    // Not yet given to the plugin: it still holds what it had.
    EXPECT_EQ(robot.parameter(robot_ns + "rtdePort"), ParameterValue{std::int32_t{30004}});
    graph.run_period();
    EXPECT_FALSE(robot.parameter_changes_pending());
    EXPECT_EQ(robot.parameter(robot_ns + "host"), ParameterValue{std::string("ur5.lab.example")});
    EXPECT_EQ(robot.parameter(robot_ns + "rtdePort"), ParameterValue{std::int32_t{30010}});
    EXPECT_EQ(robot.parameter(robot_ns + "scriptPort"), ParameterValue{std::int32_t{30002}});
    EXPECT_EQ(robot.parameter_messages_dropped(), 0u);
    // And so into the state a session keeps.
    EXPECT_THAT(robot.save_state(), HasSubstr("ur5.lab.example"));
}

TEST(InstanceParameters, AValueOfTheWrongTypeOrOutOfRangeIsRefusedWithItsReason) {
    World world;
    OfflineGraph graph(world, 48000.0, 256);
    Instance& robot = graph.add_plugin(robot_uri, "Duet Robot");
    const auto refusal = [&](const std::string& uri, const ParameterValue& value) {
        try {
            robot.set_parameter(uri, value);
        } catch (const HostError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_THAT(refusal(robot_ns + "rtdePort", std::int32_t{70000}),
                HasSubstr("RTDE port takes 1 to 65535, not 70000"));
    EXPECT_THAT(refusal(robot_ns + "rtdePort", std::string("30004")),
                HasSubstr("RTDE port takes a whole number"));
    EXPECT_THAT(refusal(robot_ns + "nowhere", std::int32_t{1}), HasSubstr("no parameter"));
    EXPECT_FALSE(robot.parameter_changes_pending());
    graph.run_period();
    EXPECT_EQ(robot.parameter(robot_ns + "rtdePort"), ParameterValue{std::int32_t{30004}});
}

TEST(InstanceParameters, TextReadsAsTheParametersType) {
    ParameterInfo port{"urn:port", "Port", "", ParameterType::integer, 1.0, 65535.0, ""};
    EXPECT_EQ(parameter_from_text(port, "30004"), ParameterValue{std::int32_t{30004}});
    EXPECT_EQ(parameter_from_text(port, "30004x"), std::nullopt);
    EXPECT_EQ(parameter_from_text(port, ""), std::nullopt);
    EXPECT_EQ(parameter_from_text(port, "99999999999"), std::nullopt);
    ParameterInfo gain{"urn:gain", "Gain", "", ParameterType::floating, {}, {}, ""};
    EXPECT_EQ(parameter_from_text(gain, "0.25"), ParameterValue{0.25f});
    EXPECT_EQ(parameter_from_text(gain, "0,25"), std::nullopt);
    EXPECT_EQ(parameter_text(ParameterValue{0.25f}), "0.25");
    ParameterInfo on{"urn:on", "On", "", ParameterType::boolean, {}, {}, ""};
    EXPECT_EQ(parameter_from_text(on, "on"), ParameterValue{true});
    EXPECT_EQ(parameter_from_text(on, "0"), ParameterValue{false});
    EXPECT_EQ(parameter_from_text(on, "maybe"), std::nullopt);
    EXPECT_EQ(parameter_text(ParameterValue{true}), "1");
    ParameterInfo name{"urn:name", "Name", "", ParameterType::string, {}, {}, ""};
    EXPECT_EQ(parameter_from_text(name, "a b"), ParameterValue{std::string("a b")});
    EXPECT_THAT(parameter_problem(name, std::string("a\0b", 3)).value_or(""), HasSubstr("NUL"));
}

} // namespace
} // namespace duet::host::parameters_test
