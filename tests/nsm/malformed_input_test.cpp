// Malformed input to the NSM client: messages with wrong argument types, unknown paths and bytes
// that are not OSC at all. Each is ignored (no handler runs, nothing is replied) and the client
// goes on answering well-formed requests. All of it comes from the manager's own socket, so it
// reaches the parser (a stranger's datagrams do not: foreign_sender_test.cpp).
#include "client_fixture.hpp"

#include <cstdint>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace duet::nsm::test {
namespace {

/// An OSC string: the bytes, a NUL, padded with NULs to a multiple of 4.
std::string osc_string(const std::string& s) {
    std::string out = s;
    out.push_back('\0');
    while (out.size() % 4 != 0)
        out.push_back('\0');
    return out;
}

class NsmMalformedInputTest : public NsmRecordingClientTest {
protected:
    void SetUp() override {
        NsmRecordingClientTest::SetUp();
        after_announce = fake.received().size();
    }

    /// A well-formed open after the malformed input is handled and replied to, once.
    void expect_still_working() {
        fake.open(client->port(), "/s/Duet.nOK", "Duet", "Duet.nOK");
        ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
        EXPECT_EQ(opened, (std::vector<std::string>{"/s/Duet.nOK"}));
        EXPECT_EQ(saves, 0);
        EXPECT_EQ(fake.paths_after(after_announce), (std::vector<std::string>{"/reply"}));
        EXPECT_FALSE(client->announce_error().has_value());
        EXPECT_EQ(client->manager_name(), "Fake Session Manager");
    }

    std::size_t after_announce = 0;
};

TEST_F(NsmMalformedInputTest, WrongArgumentTypesAreIgnored) {
    const int port = client->port();
    lo_message open_ints = lo_message_new();
    for (int i = 0; i < 3; ++i)
        lo_message_add_int32(open_ints, i);
    fake.send(port, "/nsm/client/open", open_ints);
    lo_message open_short = lo_message_new();
    lo_message_add_string(open_short, "/s/only-a-path");
    lo_message_add_string(open_short, "Duet");
    fake.send(port, "/nsm/client/open", open_short);
    lo_message open_long = lo_message_new();
    for (const char* part : {"/s/a", "b", "c", "d"})
        lo_message_add_string(open_long, part);
    fake.send(port, "/nsm/client/open", open_long);
    lo_message open_blob_ish = lo_message_new();
    lo_message_add_string(open_blob_ish, "/s/a");
    lo_message_add_float(open_blob_ish, 1.5f);
    lo_message_add_string(open_blob_ish, "c");
    fake.send(port, "/nsm/client/open", open_blob_ish);
    lo_message save_with_argument = lo_message_new();
    lo_message_add_int32(save_with_argument, 1);
    fake.send(port, "/nsm/client/save", save_with_argument);
    lo_message short_error = lo_message_new();
    lo_message_add_string(short_error, "/nsm/server/announce");
    lo_message_add_string(short_error, "no code");
    fake.send(port, "/error", short_error);
    lo_message short_reply = lo_message_new();
    lo_message_add_int32(short_reply, 7);
    fake.send(port, "/reply", short_reply);
    expect_still_working();
}

TEST_F(NsmMalformedInputTest, UnknownPathsAreIgnored) {
    const int port = client->port();
    fake.send_empty(port, "/nsm/client/format_hard_disk");
    fake.send_empty(port, "/nsm/client");
    fake.send_empty(port, "/");
    lo_message with_args = lo_message_new();
    lo_message_add_string(with_args, "x");
    lo_message_add_int32(with_args, 3);
    fake.send(port, "/duet/unknown", with_args);
    expect_still_working();
}

TEST_F(NsmMalformedInputTest, BytesThatAreNotOscAreIgnored) {
    const int port = client->port();
    fake.send_raw(port, "");
    fake.send_raw(port, "hello, not OSC");
    fake.send_raw(port, std::string(1, '\0'));
    // A path without its NUL padding.
    fake.send_raw(port, "/nsm/client/open");
    // A path and no type tag string.
    fake.send_raw(port, osc_string("/nsm/client/save"));
    // A type tag string without its leading ','.
    fake.send_raw(port, osc_string("/nsm/client/save") + osc_string("sss"));
    // Type tags promising three strings and data for none.
    fake.send_raw(port, osc_string("/nsm/client/open") + osc_string(",sss"));
    // Three strings, the last one unterminated.
    fake.send_raw(port, osc_string("/nsm/client/open") + osc_string(",sss") + osc_string("/s/x") +
                            osc_string("D") + "abc");
    // Type tags promising an int, given two bytes.
    fake.send_raw(port, osc_string("/nsm/client/open") + osc_string(",i") + std::string(2, '\1'));
    // A bundle whose element claims more bytes than there are.
    std::string bundle = osc_string("#bundle") + std::string(8, '\0');
    bundle += std::string("\x00\x01\x00\x00", 4) + osc_string("/nsm/client/save");
    fake.send_raw(port, bundle);
    // A bundle with a negative element size.
    fake.send_raw(port, osc_string("#bundle") + std::string(8, '\0') + "\xff\xff\xff\xf0");
    // Random bytes, with and without a leading '/'.
    std::mt19937 random(1234);
    for (int i = 0; i < 50; ++i) {
        std::string bytes(1 + random() % 200, '\0');
        for (char& c : bytes)
            c = static_cast<char>(random() & 0xff);
        if (i % 2 == 0)
            bytes[0] = '/';
        fake.send_raw(port, bytes);
    }
    expect_still_working();
}

} // namespace
} // namespace duet::nsm::test
