#pragma once
// What the engine's JACK tests share: a private jackd (48 kHz, 1024-frame periods: the test
// machine is shared and loaded), a client that looks at the server's graph, and the options that
// open a rehearsal on that server with client names unique to this test process.
#include "engine/rehearsal.hpp"
#include "jack/client.hpp"
#include "support/jack_server.hpp"
#include "support/paths.hpp"

#include <filesystem>
#include <set>
#include <system_error>
#include <string>

#include <gtest/gtest.h>

#include <jack/jack.h>
#include <unistd.h>

namespace duet::engine::test {

inline duet::test::JackServer::Options server_options() {
    duet::test::JackServer::Options options;
    options.period = 1024;
    return options;
}

/// A folder in the build tree for one test's files, made for it and removed after it.
struct ScratchDir {
    explicit ScratchDir(const std::string& name)
        : path(duet::test::binary_dir() / (name + "-" + std::to_string(getpid()))) {
        std::filesystem::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    const std::filesystem::path path;
};

class EngineJackTest : public ::testing::Test {
protected:
    duet::test::JackServer server{server_options()};
    jack::Client observer{server.client_name("observer"), server.name()};
    /// Appended to every client name of the sessions the tests open ("-<tag>").
    std::string suffix = server.client_name("");

    RehearsalOptions options() const {
        RehearsalOptions o;
        o.server.name = server.name();
        o.server.may_start = false;
        o.helper_suffix = suffix;
        return o;
    }

    /// The clients that have ports on the server, other than the observer.
    std::set<std::string> clients() {
        std::set<std::string> names;
        const char** ports = jack_get_ports(observer.handle(), nullptr, nullptr, 0);
        for (const char** port = ports; port != nullptr && *port != nullptr; ++port) {
            const std::string name = *port;
            const std::string client = name.substr(0, name.find(':'));
            if (client != observer.name() && client != "system")
                names.insert(client);
        }
        jack_free(ports);
        return names;
    }

    /// The session's clients (those the demo and the engine open, with ports or without) that
    /// the server still has, and every other client with ports.
    std::set<std::string> leftovers() {
        std::set<std::string> names = clients();
        for (const char* base :
             {"Duet", "Duet Accompanist", "Duet Robot", "Duet Meter", "Duet Synth", "Duet Player",
              "Duet Take Melody", "Duet Take Chords"}) {
            const std::string name = base + suffix;
            if (char* uuid = jack_get_uuid_for_client_name(observer.handle(), name.c_str())) {
                jack_free(uuid);
                names.insert(name);
            }
        }
        return names;
    }

    static std::filesystem::path melody(const char* name = "frere_jacques.mid") {
        return duet::test::resource(std::filesystem::path("melodies") / name);
    }
};

} // namespace duet::engine::test
