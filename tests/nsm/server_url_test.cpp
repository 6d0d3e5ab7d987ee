// The pure parts of the NSM client: the NSM_URL parser, capability lists and the session file
// convention.
#include "nsm/capabilities.hpp"
#include "nsm/server_url.hpp"
#include "nsm/session_file.hpp"

#include <gtest/gtest.h>

namespace duet::nsm {
namespace {

TEST(NsmServerUrl, ParsesHostAndPort) {
    EXPECT_EQ(parse_server_url("osc.udp://studio.local:18273/"),
              (ServerUrl{"studio.local", 18273}));
    EXPECT_EQ(parse_server_url("osc.udp://127.0.0.1:1"), (ServerUrl{"127.0.0.1", 1}));
    EXPECT_EQ(parse_server_url("osc.udp://box:65535/some/path"), (ServerUrl{"box", 65535}));
    EXPECT_EQ(parse_server_url("osc.udp://[::1]:7000/"), (ServerUrl{"::1", 7000}));
}

TEST(NsmServerUrl, RejectsBadUrlsNamingThem) {
    for (const std::string url : {"",
                                  "studio:1234",
                                  "osc.udp://",
                                  "osc.udp://studio/",
                                  "osc.udp://studio:/",
                                  "osc.udp://:1234/",
                                  "osc.udp://studio:0/",
                                  "osc.udp://studio:65536/",
                                  "osc.udp://studio:123456/",
                                  "osc.udp://studio:12a4/",
                                  "osc.udp://studio:-1/",
                                  "osc.udp://studio:+1/",
                                  "osc.udp://stu dio:1234/",
                                  "osc.udp://a:b:1234/",
                                  "osc.udp://[::1/",
                                  "osc.udp://[]:1234/",
                                  "osc.udp://[::1]/",
                                  "osc.udp://[zz]:1/",
                                  "osc.tcp://studio:1234/",
                                  "osc.unix://duet.socket"}) {
        try {
            parse_server_url(url);
            ADD_FAILURE() << "accepted '" << url << "'";
        } catch (const UrlError& e) {
            EXPECT_NE(std::string(e.what()).find("'" + url + "'"), std::string::npos) << e.what();
        }
    }
}

TEST(NsmServerUrl, SaysWhenOnlyTheProtocolIsWrong) {
    try {
        parse_server_url("osc.tcp://studio:1234/");
        FAIL() << "accepted";
    } catch (const UrlError& e) {
        EXPECT_NE(std::string(e.what()).find("only osc.udp:// is supported"), std::string::npos);
    }
}

TEST(NsmCapabilities, MatchesWholeNames) {
    EXPECT_TRUE(has_capability(":dirty:message:", "dirty"));
    EXPECT_TRUE(has_capability(":dirty:message:", ":message:"));
    EXPECT_TRUE(has_capability("switch", "switch"));
    EXPECT_FALSE(has_capability(":dirty:message:", "dir"));
    EXPECT_FALSE(has_capability(":dirty:message:", "progress"));
    EXPECT_FALSE(has_capability(":optional-gui:", "gui"));
    EXPECT_FALSE(has_capability("", "dirty"));
    EXPECT_FALSE(has_capability(":dirty:", ""));
    EXPECT_FALSE(has_capability(":dirty:", "::"));
}

TEST(NsmSessionFile, IsSessionJsonInTheDirectoryNsmAssigns) {
    EXPECT_EQ(session_file("/home/u/.local/share/nsm/song/Duet.nABCD"),
              std::filesystem::path("/home/u/.local/share/nsm/song/Duet.nABCD/session.json"));
    EXPECT_EQ(session_file("/s/Duet.nABCD/"), std::filesystem::path("/s/Duet.nABCD/session.json"));
}

} // namespace
} // namespace duet::nsm
