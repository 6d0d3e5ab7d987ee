// Only the session manager commands the client: it listens on loopback when the manager is on this
// machine, and a well-formed /nsm/client/open or save from any other socket does nothing. Each test
// lets the manager send a request after the stranger's; datagrams on one path arrive in order, so
// when the manager's request has been answered the stranger's has been read (or dropped) before.
#include "client_fixture.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet::nsm::test {
namespace {

/// A liblo server on another port: somebody on the network who is not the session manager.
class Stranger {
public:
    Stranger() : server_(lo_server_new_with_proto(nullptr, LO_UDP, nullptr)) {
        if (server_ == nullptr)
            throw std::runtime_error("cannot open the stranger's UDP port");
    }
    ~Stranger() { lo_server_free(server_); }
    Stranger(const Stranger&) = delete;
    Stranger& operator=(const Stranger&) = delete;

    void send(int client_port, const char* path, lo_message message) {
        const std::string port = std::to_string(client_port);
        lo_address target = lo_address_new_with_proto(LO_UDP, "127.0.0.1", port.c_str());
        lo_send_message_from(target, server_, path, message);
        lo_address_free(target);
        lo_message_free(message);
    }

    void open(int client_port, const std::string& path) {
        lo_message request = lo_message_new();
        lo_message_add_string(request, path.c_str());
        lo_message_add_string(request, "Duet");
        lo_message_add_string(request, "Duet.nEVIL");
        send(client_port, "/nsm/client/open", request);
    }

private:
    lo_server server_;
};

using NsmForeignSenderTest = NsmRecordingClientTest;

TEST_F(NsmForeignSenderTest, ListensOnLoopbackForALocalManager) {
    EXPECT_EQ(client->local_address(), "127.0.0.1");
}

TEST_F(NsmForeignSenderTest, OpenAndSaveFromAnotherSocketDoNothing) {
    Stranger stranger;
    stranger.open(client->port(), "/tmp/written-where-a-stranger-says");
    stranger.send(client->port(), "/nsm/client/save", lo_message_new());
    stranger.send(client->port(), "/nsm/client/session_is_loaded", lo_message_new());

    fake.open(client->port(), "/s/Duet.nOK", "Duet", "Duet.nOK");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(opened, (std::vector<std::string>{"/s/Duet.nOK"}));
    EXPECT_EQ(saves, 0);
    EXPECT_EQ(loaded, 0);
    EXPECT_EQ(client->session_path(), "/s/Duet.nOK");
    EXPECT_EQ(client->client_id(), "Duet.nOK");
}

TEST_F(NsmForeignSenderTest, AStrangerCannotFakeTheAnnounceReplyOrAnError) {
    Stranger stranger;
    lo_message refusal = lo_message_new();
    lo_message_add_string(refusal, "/nsm/server/announce");
    lo_message_add_int32(refusal, static_cast<int>(ErrorCode::blacklisted));
    lo_message_add_string(refusal, "go away");
    stranger.send(client->port(), "/error", refusal);
    lo_message reply = lo_message_new();
    for (const char* part : {"/nsm/server/announce", "Hi", "Evil Session Manager", ":x:"})
        lo_message_add_string(reply, part);
    stranger.send(client->port(), "/reply", reply);

    fake.send_empty(client->port(), "/nsm/client/session_is_loaded");
    ASSERT_TRUE(wait_until(*client, [&] { return loaded == 1; }));
    EXPECT_TRUE(client->announced());
    EXPECT_FALSE(client->announce_error().has_value());
    EXPECT_EQ(client->manager_name(), "Fake Session Manager");
}

TEST_F(NsmForeignSenderTest, RawDatagramsFromAnotherSocketDoNothing) {
    const std::string open_request = [] {
        lo_message request = lo_message_new();
        for (const char* part : {"/tmp/evil", "Duet", "Duet.nEVIL"})
            lo_message_add_string(request, part);
        std::size_t size = 0;
        void* bytes = lo_message_serialise(request, "/nsm/client/open", nullptr, &size);
        lo_message_free(request);
        std::string datagram(static_cast<const char*>(bytes), size);
        std::free(bytes);
        return datagram;
    }();
    for (int i = 0; i < 20; ++i)
        send_datagram(client->port(), open_request);

    fake.open(client->port(), "/s/Duet.nOK", "Duet", "Duet.nOK");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(opened, (std::vector<std::string>{"/s/Duet.nOK"}));
}

} // namespace
} // namespace duet::nsm::test
