// The fixture of the NSM client tests: a fake NSM server, and waits that poll both sides.
#pragma once

#include "fake_nsm_server.hpp"
#include "nsm/nsm_client.hpp"
#include "support/eventually.hpp"

#include <chrono>
#include <memory>

#include <gtest/gtest.h>

namespace duet::nsm::test {

class NsmClientTest : public ::testing::Test {
protected:
    /// Polls the fake server and `client` until `condition` holds or 5 s passed.
    template <class Condition>
    bool wait_until(Client& client, Condition condition) {
        return duet::test::eventually(
            [&] {
                fake.poll();
                client.poll();
                fake.poll();
                return condition();
            },
            std::chrono::seconds(5));
    }

    /// A client of the fake server; its announce is on the way.
    std::unique_ptr<Client> make_client(AnnounceInfo info, Handlers handlers = {}) {
        return std::make_unique<Client>(fake.url(), std::move(info), std::move(handlers));
    }

    /// A client with `capabilities`, announced: the fake server got its announce and replied.
    std::unique_ptr<Client> announced_client(const std::string& capabilities,
                                             Handlers handlers = {}) {
        auto client = make_client({"Duet", capabilities, "duet", 0}, std::move(handlers));
        EXPECT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
        fake.reply_announce(client->port(), "Howdy", "Fake Session Manager", ":server-control:");
        EXPECT_TRUE(wait_until(*client, [&] { return client->announced(); }));
        return client;
    }

    FakeNsmServer fake;
};

} // namespace duet::nsm::test
