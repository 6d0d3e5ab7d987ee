// The NSM server address from NSM_URL, e.g. "osc.udp://studio.local:18273/".
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace duet::nsm {

/// A bad NSM_URL: unparsable, an unsupported protocol, or a host that does not resolve. The
/// message names the URL.
class UrlError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The parts of an NSM server URL.
struct ServerUrl {
    std::string host;       ///< Host name or address; an IPv6 address without its brackets.
    std::uint16_t port = 0; ///< UDP port, 1 to 65535.

    friend bool operator==(const ServerUrl&, const ServerUrl&) = default;
};

/// Parses `osc.udp://HOST:PORT/` (the path after the port, if any, must start with '/' and is
/// ignored; HOST may be `[v6 address]`). Only UDP is accepted: nsmd speaks UDP alone. Does not
/// resolve the host. Throws UrlError naming the URL and what is wrong with it.
ServerUrl parse_server_url(std::string_view url);

} // namespace duet::nsm
