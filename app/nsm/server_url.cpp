#include "nsm/server_url.hpp"

#include <charconv>

namespace duet::nsm {

namespace {

constexpr std::string_view udp_scheme = "osc.udp://";

[[noreturn]] void fail(std::string_view url, std::string_view reason) {
    throw UrlError("bad NSM_URL '" + std::string(url) + "': " + std::string(reason));
}

bool valid_host_char(char c) {
    const auto u = static_cast<unsigned char>(c);
    return u > 0x20 && u != 0x7f && c != '/' && c != '@' && c != '[' && c != ']';
}

} // namespace

ServerUrl parse_server_url(std::string_view url) {
    if (!url.starts_with(udp_scheme)) {
        if (url.starts_with("osc.tcp://") || url.starts_with("osc.unix://"))
            fail(url, "only osc.udp:// is supported");
        fail(url, "expected osc.udp://HOST:PORT/");
    }
    std::string_view rest = url.substr(udp_scheme.size());
    const auto slash = rest.find('/');
    const std::string_view authority = rest.substr(0, slash);

    ServerUrl parsed;
    std::string_view port_text;
    if (authority.starts_with('[')) {
        const auto close = authority.find(']');
        if (close == std::string_view::npos)
            fail(url, "unclosed '[' in the host");
        const auto host = authority.substr(1, close - 1);
        for (const char c : host)
            if (!(c == ':' || c == '.' || c == '%' || (c >= '0' && c <= '9') ||
                  (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F')))
                fail(url, "bad character in the IPv6 address");
        if (host.empty())
            fail(url, "empty host");
        parsed.host = std::string(host);
        const auto after = authority.substr(close + 1);
        if (!after.starts_with(':'))
            fail(url, "missing ':PORT' after the host");
        port_text = after.substr(1);
    } else {
        const auto colon = authority.find(':');
        if (colon == std::string_view::npos)
            fail(url, "missing ':PORT' after the host");
        const auto host = authority.substr(0, colon);
        if (host.empty())
            fail(url, "empty host");
        for (const char c : host)
            if (!valid_host_char(c))
                fail(url, "bad character in the host");
        parsed.host = std::string(host);
        port_text = authority.substr(colon + 1);
    }
    if (port_text.empty() || port_text.size() > 5)
        fail(url, "the port must be a number from 1 to 65535");
    unsigned port = 0;
    const auto [end, ec] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (ec != std::errc() || end != port_text.data() + port_text.size() || port == 0 ||
        port > 65535)
        fail(url, "the port must be a number from 1 to 65535");
    parsed.port = static_cast<std::uint16_t>(port);
    return parsed;
}

} // namespace duet::nsm
