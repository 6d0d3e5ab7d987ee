// The NSM client against the fake NSM server over real OSC on UDP loopback: the announce
// handshake, open, save, session_is_loaded, dirtiness, status messages, progress, the optional GUI,
// and the environment.
#include "client_fixture.hpp"

#include <cstdlib>
#include <stdexcept>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::nsm::test {
namespace {

std::string text(const Argument& argument) {
    return std::get<std::string>(argument);
}
int integer(const Argument& argument) {
    return std::get<int>(argument);
}

TEST_F(NsmClientTest, AnnounceCarriesTheApplicationsFields) {
    auto client = make_client({"Duet", ":dirty:message:switch:", "/usr/bin/duet", 4242});
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
    const Received& announce = fake.received().at(0);
    EXPECT_EQ(announce.types, "sssiii");
    ASSERT_EQ(announce.args.size(), 6u);
    EXPECT_EQ(text(announce.args[0]), "Duet");
    EXPECT_EQ(text(announce.args[1]), ":dirty:message:switch:");
    EXPECT_EQ(text(announce.args[2]), "/usr/bin/duet");
    EXPECT_EQ(integer(announce.args[3]), 1);
    EXPECT_EQ(integer(announce.args[4]), 1);
    EXPECT_EQ(integer(announce.args[5]), 4242);
    // Sent from the socket the client listens on, so the replies come back to it.
    EXPECT_EQ(announce.source_port, client->port());
    EXPECT_FALSE(client->announced());
    EXPECT_FALSE(client->announce_error().has_value());
}

TEST_F(NsmClientTest, AnnounceDefaultsToThisProcesssId) {
    auto client = make_client({"Duet", ":dirty:", "duet", 0});
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
    EXPECT_EQ(integer(fake.received().at(0).args.at(5)), static_cast<int>(::getpid()));
}

TEST_F(NsmClientTest, DefaultAnnounceInfoIsDuetWithDirtyAndMessage) {
    const AnnounceInfo info;
    EXPECT_EQ(info.application_name, "Duet");
    EXPECT_EQ(info.capabilities, ":dirty:message:");
}

TEST_F(NsmClientTest, ServerReplyPutsTheClientUnderSessionManagement) {
    auto client = make_client({"Duet", ":dirty:", "duet", 0});
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
    fake.reply_announce(client->port(), "Welcome to the fake", "Fake Session Manager",
                        ":server-control:broadcast:optional-gui:");
    ASSERT_TRUE(wait_until(*client, [&] { return client->announced(); }));
    EXPECT_EQ(client->server_message(), "Welcome to the fake");
    EXPECT_EQ(client->manager_name(), "Fake Session Manager");
    EXPECT_EQ(client->server_capabilities(), ":server-control:broadcast:optional-gui:");
    EXPECT_TRUE(has_capability(client->server_capabilities(), "broadcast"));
}

TEST_F(NsmClientTest, ServerErrorToTheAnnounceIsKept) {
    auto client = make_client({"Duet", ":dirty:", "duet", 0});
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
    lo_message error = lo_message_new();
    lo_message_add_string(error, "/nsm/server/announce");
    lo_message_add_int32(error, static_cast<int>(ErrorCode::incompatible_api));
    lo_message_add_string(error, "API too new");
    fake.send(client->port(), "/error", error);
    ASSERT_TRUE(wait_until(*client, [&] { return client->announce_error().has_value(); }));
    EXPECT_EQ(client->announce_error()->code, -2);
    EXPECT_EQ(client->announce_error()->message, "API too new");
    EXPECT_FALSE(client->announced());
}

TEST_F(NsmClientTest, ReplyToAnotherRequestDoesNotAnnounce) {
    bool loaded = false;
    Handlers handlers;
    handlers.session_is_loaded = [&] { loaded = true; };
    auto client = make_client({"Duet", ":dirty:", "duet", 0}, handlers);
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
    lo_message reply = lo_message_new();
    for (const char* part : {"/nsm/server/save", "a", "b", "c"})
        lo_message_add_string(reply, part);
    fake.send(client->port(), "/reply", reply);
    // session_is_loaded, sent after, shows the reply has been handled.
    fake.send_empty(client->port(), "/nsm/client/session_is_loaded");
    ASSERT_TRUE(wait_until(*client, [&] { return loaded; }));
    EXPECT_FALSE(client->announced());
    EXPECT_EQ(client->manager_name(), "");
}

TEST_F(NsmClientTest, OpenCallsTheHandlerAndReplies) {
    std::vector<std::string> seen;
    Handlers handlers;
    handlers.open = [&](const std::string& path, const std::string& display_name,
                        const std::string& client_id) {
        seen = {path, display_name, client_id};
        return Result::success();
    };
    auto client = announced_client(":dirty:", handlers);
    const auto before = fake.received().size();
    fake.open(client->port(), "/sessions/song/Duet.nXYZW", "Duet", "Duet.nXYZW");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(seen, (std::vector<std::string>{"/sessions/song/Duet.nXYZW", "Duet", "Duet.nXYZW"}));
    const Received& reply = fake.received().at(before);
    EXPECT_EQ(reply.path, "/reply");
    EXPECT_EQ(reply.types, "ss");
    EXPECT_EQ(text(reply.args.at(0)), "/nsm/client/open");
    EXPECT_EQ(reply.source_port, client->port());
    EXPECT_EQ(client->session_path(), "/sessions/song/Duet.nXYZW");
    EXPECT_EQ(client->display_name(), "Duet");
    EXPECT_EQ(client->client_id(), "Duet.nXYZW");
    EXPECT_EQ(session_file(client->session_path()),
              std::filesystem::path("/sessions/song/Duet.nXYZW/session.json"));
}

TEST_F(NsmClientTest, FailingOpenRepliesWithTheErrorCodeAndMessage) {
    Handlers handlers;
    handlers.open = [](const std::string&, const std::string&, const std::string&) {
        return Result::failure("session.json is corrupt", ErrorCode::bad_project);
    };
    auto client = announced_client(":dirty:", handlers);
    fake.open(client->port(), "/sessions/song/Duet.nA", "Duet", "Duet.nA");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/error") == 1; }));
    const Received& error = fake.received().back();
    EXPECT_EQ(error.types, "sis");
    EXPECT_EQ(text(error.args.at(0)), "/nsm/client/open");
    EXPECT_EQ(integer(error.args.at(1)), -9);
    EXPECT_EQ(text(error.args.at(2)), "session.json is corrupt");
    EXPECT_EQ(fake.count("/reply"), 0);
    EXPECT_EQ(client->session_path(), "");
}

TEST_F(NsmClientTest, ThrowingOpenRepliesWithAGeneralError) {
    Handlers handlers;
    handlers.open = [](const std::string&, const std::string&, const std::string&) -> Result {
        throw std::runtime_error("disk on fire");
    };
    auto client = announced_client(":dirty:", handlers);
    fake.open(client->port(), "/s/Duet.nB", "Duet", "Duet.nB");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/error") == 1; }));
    const Received& error = fake.received().back();
    EXPECT_EQ(integer(error.args.at(1)), -1);
    EXPECT_EQ(text(error.args.at(2)), "disk on fire");
}

TEST_F(NsmClientTest, SaveCallsTheHandlerAndReplies) {
    int saves = 0;
    Handlers handlers;
    handlers.save = [&] {
        ++saves;
        return Result::success();
    };
    auto client = announced_client(":dirty:", handlers);
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(saves, 1);
    const Received& reply = fake.received().back();
    EXPECT_EQ(reply.types, "ss");
    EXPECT_EQ(text(reply.args.at(0)), "/nsm/client/save");
}

TEST_F(NsmClientTest, FailingSaveRepliesWithTheErrorCodeAndMessage) {
    Handlers handlers;
    handlers.save = [] { return Result::failure("read-only file system", ErrorCode::not_now); };
    auto client = announced_client(":dirty:", handlers);
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/error") == 1; }));
    const Received& error = fake.received().back();
    EXPECT_EQ(error.types, "sis");
    EXPECT_EQ(text(error.args.at(0)), "/nsm/client/save");
    EXPECT_EQ(integer(error.args.at(1)), -8);
    EXPECT_EQ(text(error.args.at(2)), "read-only file system");
}

TEST_F(NsmClientTest, WithoutHandlersOpenAndSaveSucceed) {
    auto client = announced_client(":dirty:");
    fake.open(client->port(), "/s/Duet.nC", "Duet", "Duet.nC");
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 2; }));
    EXPECT_EQ(fake.count("/error"), 0);
    EXPECT_EQ(client->client_id(), "Duet.nC");
}

TEST_F(NsmClientTest, SessionIsLoadedCallsTheHandler) {
    int loaded = 0;
    Handlers handlers;
    handlers.session_is_loaded = [&] { ++loaded; };
    auto client = announced_client(":dirty:", handlers);
    fake.send_empty(client->port(), "/nsm/client/session_is_loaded");
    ASSERT_TRUE(wait_until(*client, [&] { return loaded == 1; }));
}

TEST_F(NsmClientTest, DirtinessIsSentOnChangesOnly) {
    auto client = make_client({"Duet", ":dirty:message:", "duet", 0});
    // Before the announce reply nothing is sent, but the state is kept.
    client->set_dirty(true);
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/server/announce") == 1; }));
    fake.reply_announce(client->port(), "Hi", "Fake", "");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/client/is_dirty") == 1; }));
    client->set_dirty(true);
    client->set_dirty(false);
    client->set_dirty(false);
    client->set_dirty(true);
    client->set_dirty(false);
    // A message after the changes: once it is in, everything before it is too.
    client->message(1, "end");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/client/message") == 1; }));
    EXPECT_EQ(fake.paths_after(1),
              (std::vector<std::string>{"/nsm/client/is_dirty", "/nsm/client/is_clean",
                                        "/nsm/client/is_dirty", "/nsm/client/is_clean",
                                        "/nsm/client/message"}));
    EXPECT_FALSE(client->dirty());
}

TEST_F(NsmClientTest, SuccessfulSaveMarksTheClientClean) {
    auto client = announced_client(":dirty:message:");
    client->set_dirty(true);
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_FALSE(client->dirty());
    // The server marked the client clean on the reply: no is_clean is sent, is_dirty is again.
    client->set_dirty(false);
    client->set_dirty(true);
    client->message(0, "end");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/client/message") == 1; }));
    EXPECT_EQ(fake.paths_after(1),
              (std::vector<std::string>{"/nsm/client/is_dirty", "/reply", "/nsm/client/is_dirty",
                                        "/nsm/client/message"}));
}

TEST_F(NsmClientTest, MessageAndProgressCarryClampedValues) {
    auto client = announced_client(":message:progress:");
    client->message(2, "Loading the model");
    client->message(9, "Too loud");
    client->progress(0.25f);
    client->progress(4.0f);
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/client/progress") == 2; }));
    const auto& received = fake.received();
    ASSERT_EQ(received.size(), 5u);
    EXPECT_EQ(received[1].types, "is");
    EXPECT_EQ(integer(received[1].args.at(0)), 2);
    EXPECT_EQ(text(received[1].args.at(1)), "Loading the model");
    EXPECT_EQ(integer(received[2].args.at(0)), 3);
    EXPECT_EQ(received[3].types, "f");
    EXPECT_EQ(std::get<float>(received[3].args.at(0)), 0.25f);
    EXPECT_EQ(std::get<float>(received[4].args.at(0)), 1.0f);
}

TEST_F(NsmClientTest, NothingIsSentForCapabilitiesNotAnnounced) {
    auto client = announced_client("");
    client->set_dirty(true);
    client->message(1, "ignored");
    client->progress(0.5f);
    client->set_gui_visible(true);
    // The save reply, sent after, shows anything sent before it has arrived.
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(fake.paths_after(1), (std::vector<std::string>{"/reply"}));
}

TEST_F(NsmClientTest, NothingIsSentBeforeTheAnnounceReply) {
    auto client = make_client({"Duet", ":dirty:message:progress:", "duet", 0});
    client->message(1, "early");
    client->progress(0.5f);
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(fake.paths_after(0), (std::vector<std::string>{"/nsm/server/announce", "/reply"}));
}

TEST_F(NsmClientTest, OptionalGuiStateAndRequests) {
    int shows = 0;
    int hides = 0;
    Handlers handlers;
    handlers.show_gui = [&] { ++shows; };
    handlers.hide_gui = [&] { ++hides; };
    auto client = announced_client(":optional-gui:", handlers);
    // The initial state follows the announce reply.
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/client/gui_is_hidden") == 1; }));
    fake.send_empty(client->port(), "/nsm/client/show_optional_gui");
    ASSERT_TRUE(wait_until(*client, [&] { return shows == 1; }));
    client->set_gui_visible(true);
    client->set_gui_visible(true);
    fake.send_empty(client->port(), "/nsm/client/hide_optional_gui");
    ASSERT_TRUE(wait_until(*client, [&] { return hides == 1; }));
    client->set_gui_visible(false);
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/nsm/client/gui_is_hidden") == 2; }));
    EXPECT_EQ(fake.paths_after(1),
              (std::vector<std::string>{"/nsm/client/gui_is_hidden", "/nsm/client/gui_is_shown",
                                        "/nsm/client/gui_is_hidden"}));
}

TEST_F(NsmClientTest, GuiRequestsAreIgnoredWithoutOptionalGui) {
    int shows = 0;
    Handlers handlers;
    handlers.show_gui = [&] { ++shows; };
    handlers.save = [] { return Result::success(); };
    auto client = announced_client(":dirty:", handlers);
    fake.send_empty(client->port(), "/nsm/client/show_optional_gui");
    fake.send_empty(client->port(), "/nsm/client/save");
    ASSERT_TRUE(wait_until(*client, [&] { return fake.count("/reply") == 1; }));
    EXPECT_EQ(shows, 0);
}

TEST(NsmEnvironment, UrlComesFromNsmUrl) {
    ::setenv("NSM_URL", "osc.udp://studio:18273/", 1);
    EXPECT_EQ(Client::url_from_environment(), "osc.udp://studio:18273/");
    ::setenv("NSM_URL", "", 1);
    EXPECT_EQ(Client::url_from_environment(), std::nullopt);
    ::unsetenv("NSM_URL");
    EXPECT_EQ(Client::url_from_environment(), std::nullopt);
}

TEST(NsmBadUrl, ThrowsNamingTheUrl) {
    for (const std::string url :
         {"not a url", "osc.udp://127.0.0.1/", "osc.udp://127.0.0.1:0/", "osc.udp://:9000/",
          "osc.udp://127.0.0.1:70000/", "osc.tcp://127.0.0.1:9000/",
          "osc.udp://no-such-host.invalid:9000/"}) {
        try {
            Client client(url, {}, {});
            ADD_FAILURE() << "no exception for " << url;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(url), std::string::npos) << e.what();
        }
    }
}

TEST(NsmBadUrl, UnresolvableHostSaysSo) {
    try {
        Client client("osc.udp://no-such-host.invalid:9000/", {}, {});
        FAIL() << "no exception";
    } catch (const UrlError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot resolve host 'no-such-host.invalid'"),
                  std::string::npos)
            << e.what();
    }
}

} // namespace
} // namespace duet::nsm::test
