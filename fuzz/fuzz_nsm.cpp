// Fuzzes the NSM client's outside input: the input is parsed as an NSM_URL (accepted with a host
// and a port, or rejected with UrlError, nothing else), read as a capability list, and sent as one
// UDP datagram to a live client, which must drop or handle it without harm.
#include "nsm/nsm_client.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace {

/// A UDP socket on a loopback port, standing in for the NSM server; what it receives is drained.
struct Sink {
    Sink() {
        fd = ::socket(AF_INET, SOCK_DGRAM, 0);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        socklen_t size = sizeof address;
        if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&address), size) != 0 ||
            ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) != 0)
            std::abort();
        port = ntohs(address.sin_port);
    }
    void drain() const {
        char buffer[2048];
        while (::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT) > 0) {
        }
    }
    int fd = -1;
    int port = 0;
};

struct Harness {
    Harness()
        : client(url(), {"Duet", ":dirty:message:progress:optional-gui:", "fuzz", 0}, handlers()) {
        out = ::socket(AF_INET, SOCK_DGRAM, 0);
        if (out < 0)
            std::abort();
    }
    std::string url() const { return "osc.udp://127.0.0.1:" + std::to_string(sink.port) + "/"; }
    static duet::nsm::Handlers handlers() {
        duet::nsm::Handlers h;
        h.open = [](const std::string& path, const std::string&, const std::string&) {
            return path.empty() ? duet::nsm::Result::failure("empty path")
                                : duet::nsm::Result::success();
        };
        h.save = [] { return duet::nsm::Result::success(); };
        return h;
    }
    void deliver(const std::uint8_t* data, std::size_t size) {
        sockaddr_in target{};
        target.sin_family = AF_INET;
        target.sin_port = htons(static_cast<std::uint16_t>(client.port()));
        target.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ::sendto(out, data, std::min<std::size_t>(size, 65000), 0,
                 reinterpret_cast<const sockaddr*>(&target), sizeof target);
        client.poll();
        // The client may now have replied, or been announced; exercise its senders too.
        client.set_dirty(size % 2 == 0);
        client.message(static_cast<int>(size % 7) - 2, "fuzz");
        client.progress(static_cast<float>(size % 5) / 3.0f);
        sink.drain();
    }
    Sink sink;
    duet::nsm::Client client;
    int out = -1;
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const auto parsed = duet::nsm::parse_server_url(text);
        if (parsed.host.empty() || parsed.port == 0)
            std::abort();
    } catch (const duet::nsm::UrlError&) {
    }
    if (duet::nsm::has_capability(text, "dirty") && text.find("dirty") == std::string_view::npos)
        std::abort();

    static Harness harness;
    harness.deliver(data, size);
    return 0;
}
