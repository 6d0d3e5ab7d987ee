#pragma once
// What the host engine's JACK tests share: a private jackd (48 kHz, 1024-frame periods, as the
// jalv tests use: the test machine is shared and loaded), the LV2 world, and a second client that
// looks at the server's graph.
#include "host/jack_instance.hpp"
#include "host/world.hpp"
#include "jack/client.hpp"
#include "support/jack_server.hpp"

#include <algorithm>
#include <cstdint>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <jack/jack.h>

namespace duet::host::test {

constexpr const char* accompanist_uri = "http://duet-music.org/plugins/accompanist";
constexpr const char* meter_uri = "http://duet-music.org/plugins/meter";

inline duet::test::JackServer::Options server_options() {
    duet::test::JackServer::Options options;
    options.period = 1024;
    return options;
}

class HostJackTest : public ::testing::Test {
protected:
    duet::test::JackServer server{server_options()};
    World world;
    jack::Client observer{server.client_name("observer"), server.name()};

    InstanceOptions options() const {
        InstanceOptions options;
        options.server = server.name();
        return options;
    }

    /// The full names of the ports of client `client`, as the server lists them.
    std::set<std::string> ports_of(const std::string& client) {
        std::set<std::string> names;
        const char** ports = jack_get_ports(observer.handle(), nullptr, nullptr, 0);
        for (const char** port = ports; port != nullptr && *port != nullptr; ++port) {
            const std::string name = *port;
            if (name.rfind(client + ":", 0) == 0)
                names.insert(name);
        }
        jack_free(ports);
        return names;
    }

    /// Whether a client called exactly `name` could open on the server now (the name is free).
    bool name_is_free(const std::string& name) {
        jack_status_t status{};
        const auto flags =
            static_cast<jack_options_t>(JackNoStartServer | JackServerName | JackUseExactName);
        jack_client_t* probe =
            jack_client_open(name.c_str(), flags, &status, server.name().c_str());
        if (probe == nullptr)
            return false;
        jack_client_close(probe);
        return true;
    }
};

} // namespace duet::host::test
