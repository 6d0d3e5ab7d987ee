// The fixture of the NSM client tests: a fake NSM server, and waits that poll both sides.
#pragma once

#include "fake_nsm_server.hpp"
#include "nsm/nsm_client.hpp"
#include "support/eventually.hpp"

#include <chrono>
#include <memory>
#include <string>
#include <vector>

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

/// An announced client (":dirty:") whose handlers record what they are asked to do.
class NsmRecordingClientTest : public NsmClientTest {
protected:
    void SetUp() override {
        handlers.open = [this](const std::string& path, const std::string&, const std::string&) {
            opened.push_back(path);
            return Result::success();
        };
        handlers.save = [this] {
            ++saves;
            return Result::success();
        };
        handlers.session_is_loaded = [this] { ++loaded; };
        client = announced_client(":dirty:", handlers);
    }

    Handlers handlers;
    std::unique_ptr<Client> client;
    std::vector<std::string> opened; ///< the paths of the opens, in order
    int saves = 0;
    int loaded = 0; ///< session_is_loaded notifications
};

} // namespace duet::nsm::test
