// The private JACK server fixture: it answers under its own name, with the options asked for, and
// it is gone (stopped and reaped) afterwards.
#include "jack/client.hpp"
#include "jack/midi_recorder.hpp"
#include "support/jack_server.hpp"

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>

namespace duet::test {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

// kill(pid, 0) probes for a process without signalling it; ESRCH means there is none.
bool process_exists(pid_t pid) {
    return kill(pid, 0) == 0 || errno != ESRCH;
}

TEST(JackServer, AnswersUnderItsOwnNameWithTheRequestedSettings) {
    JackServer::Options options;
    options.sample_rate = 44100;
    options.period = 128;
    JackServer server(options);
    EXPECT_THAT(server.name(), StartsWith("duet-test-slot-"));
    jack::Client client(server.client_name("probe"), server.name());
    EXPECT_EQ(client.sample_rate(), 44100u);
    EXPECT_EQ(client.buffer_size(), 128u);
}

// A jackd killed outright keeps its row in JACK's table of 8 servers; the next server of its
// name takes the row back. Ten servers killed one after another: each later one still starts.
TEST(JackServer, ServersKilledWithoutUnregisteringDoNotFillJacksTable) {
    for (int i = 0; i < 10; ++i) {
        JackServer server;
        ASSERT_EQ(kill(server.pid(), SIGKILL), 0);
        // The destructor reaps it and frees the slot.
    }
    JackServer last;
    jack::Client client(last.client_name("probe"), last.name());
    EXPECT_EQ(client.sample_rate(), 48000u);
}

TEST(JackServer, TwoServersInOneProcessAreIndependent) {
    JackServer first;
    JackServer second;
    EXPECT_NE(first.name(), second.name());
    EXPECT_NE(first.pid(), second.pid());
    // One name on both: each server has its own client table, so both clients get the name
    // asked for (opened one after the other, so their sockets never meet; see client_name()).
    const std::string name = first.client_name("probe");
    jack::Client on_first(name, first.name());
    jack::Client on_second(name, second.name());
    EXPECT_EQ(on_first.name(), name);
    EXPECT_EQ(on_second.name(), name);
}

TEST(JackServer, DestructorStopsAndReapsJackd) {
    pid_t pid = -1;
    {
        JackServer server;
        pid = server.pid();
        ASSERT_GT(pid, 0);
        ASSERT_TRUE(process_exists(pid));
    }
    // Reaped as well as stopped: a zombie would still answer kill(pid, 0).
    EXPECT_FALSE(process_exists(pid));
}

TEST(JackServer, StopEndsTheServerAndCanBeRepeated) {
    JackServer server;
    server.stop();
    EXPECT_FALSE(process_exists(server.pid()));
    server.stop();
    EXPECT_THROW(jack::Client(server.client_name("probe"), server.name()), jack::JackError);
}

TEST(JackServer, LeavesNothingInDevShmEvenWhenAClientOutlivesIt) {
    JackServer server;
    const jack::MidiRecorder recorder(16, server.client_name("recorder"), server.name());
    server.stop();
    // The recorder's semaphore (jack_sem.<uid>_<server>_<client>) is what jackd leaves here.
    std::vector<std::string> leftovers;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
        const std::string file = entry.path().filename().string();
        if (file.find("_" + server.name() + "_") != std::string::npos)
            leftovers.push_back(file);
    }
    EXPECT_THAT(leftovers, IsEmpty());
}

TEST(JackServer, ReportsAServerThatCannotStartWithJackdsOwnWords) {
    // jackd cannot create its semaphores under a name holding '/', prints why and exits.
    JackServer::Options options;
    options.name = "duet-test/unusable";
    try {
        JackServer server(options);
        FAIL() << "a server named 'duet-test/unusable' started";
    } catch (const std::runtime_error& error) {
        EXPECT_THAT(error.what(), HasSubstr("'duet-test/unusable'"));
        EXPECT_THAT(error.what(), HasSubstr("exited with status"));
        EXPECT_THAT(error.what(), HasSubstr("Failed to open server"));
    }
}

} // namespace
} // namespace duet::test
