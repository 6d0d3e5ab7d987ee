#include "nsm/manager_socket.hpp"

#include "nsm/server_url.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

namespace duet::nsm {

namespace {

bool is_loopback(const sockaddr_storage& address) {
    if (address.ss_family == AF_INET) {
        const auto& v4 = reinterpret_cast<const sockaddr_in&>(address);
        return (ntohl(v4.sin_addr.s_addr) >> 24) == 127;
    }
    if (address.ss_family == AF_INET6) {
        const auto& v6 = reinterpret_cast<const sockaddr_in6&>(address);
        if (IN6_IS_ADDR_LOOPBACK(&v6.sin6_addr))
            return true;
        return IN6_IS_ADDR_V4MAPPED(&v6.sin6_addr) && v6.sin6_addr.s6_addr[12] == 127;
    }
    return false;
}

/// The loopback address of `family`, port 0.
sockaddr_storage loopback_of(int family, socklen_t& length) {
    sockaddr_storage address{};
    if (family == AF_INET6) {
        auto& v6 = reinterpret_cast<sockaddr_in6&>(address);
        v6.sin6_family = AF_INET6;
        v6.sin6_addr = in6addr_loopback;
        length = sizeof v6;
    } else {
        auto& v4 = reinterpret_cast<sockaddr_in&>(address);
        v4.sin_family = AF_INET;
        v4.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        length = sizeof v4;
    }
    return address;
}

bool same_endpoint(const sockaddr_storage& a, const sockaddr_storage& b) {
    if (a.ss_family != b.ss_family)
        return false;
    if (a.ss_family == AF_INET) {
        const auto& x = reinterpret_cast<const sockaddr_in&>(a);
        const auto& y = reinterpret_cast<const sockaddr_in&>(b);
        return x.sin_port == y.sin_port && x.sin_addr.s_addr == y.sin_addr.s_addr;
    }
    if (a.ss_family == AF_INET6) {
        const auto& x = reinterpret_cast<const sockaddr_in6&>(a);
        const auto& y = reinterpret_cast<const sockaddr_in6&>(b);
        return x.sin6_port == y.sin6_port &&
               std::memcmp(&x.sin6_addr, &y.sin6_addr, sizeof x.sin6_addr) == 0;
    }
    return false;
}

[[noreturn]] void fail(int fd, const std::string& what, const std::string& url) {
    const std::string reason = std::strerror(errno);
    if (fd >= 0)
        ::close(fd);
    throw std::runtime_error("NSM: cannot " + what + " for NSM_URL '" + url + "': " + reason);
}

} // namespace

ManagerSocket::ManagerSocket(const std::string& url, const std::string& host, std::uint16_t port) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const std::string service = std::to_string(port);
    const int status = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found);
    if (status != 0 || found == nullptr)
        throw UrlError("bad NSM_URL '" + url + "': cannot resolve host '" + host +
                       "': " + ::gai_strerror(status));
    std::memcpy(&manager_, found->ai_addr, found->ai_addrlen);
    manager_length_ = found->ai_addrlen;
    ::freeaddrinfo(found);

    const int fd = ::socket(manager_.ss_family, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        fail(fd, "open a UDP socket", url);
    if (is_loopback(manager_)) {
        socklen_t length = 0;
        const sockaddr_storage local = loopback_of(manager_.ss_family, length);
        if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), length) != 0)
            fail(fd, "bind the loopback address", url);
    }
    // Connecting binds an unbound socket to the local address that routes to the manager, and
    // from then on the kernel delivers only datagrams whose source is the manager.
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&manager_), manager_length_) != 0)
        fail(fd, "reach the session manager", url);
    fd_ = fd;
}

ManagerSocket::~ManagerSocket() {
    ::close(fd_);
}

std::optional<std::size_t> ManagerSocket::receive(std::span<std::byte> buffer) {
    for (;;) {
        sockaddr_storage source{};
        socklen_t source_length = sizeof source;
        const ssize_t size = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT,
                                        reinterpret_cast<sockaddr*>(&source), &source_length);
        if (size < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK)
                return std::nullopt;
            if (errno == EINTR || errno == ECONNREFUSED)
                continue;
            return std::nullopt;
        }
        if (!same_endpoint(source, manager_)) {
            ++foreign_datagrams_;
            continue;
        }
        return static_cast<std::size_t>(size);
    }
}

bool ManagerSocket::send(std::span<const std::byte> datagram) {
    for (;;) {
        const ssize_t sent = ::send(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL);
        if (sent >= 0)
            return static_cast<std::size_t>(sent) == datagram.size();
        if (errno != EINTR)
            return false;
    }
}

int ManagerSocket::port() const {
    sockaddr_storage local{};
    socklen_t length = sizeof local;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) != 0)
        return 0;
    if (local.ss_family == AF_INET6)
        return ntohs(reinterpret_cast<const sockaddr_in6&>(local).sin6_port);
    return ntohs(reinterpret_cast<const sockaddr_in&>(local).sin_port);
}

std::string ManagerSocket::local_address() const {
    sockaddr_storage local{};
    socklen_t length = sizeof local;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) != 0)
        return {};
    char text[INET6_ADDRSTRLEN] = {};
    const void* address =
        local.ss_family == AF_INET6
            ? static_cast<const void*>(&reinterpret_cast<const sockaddr_in6&>(local).sin6_addr)
            : static_cast<const void*>(&reinterpret_cast<const sockaddr_in&>(local).sin_addr);
    if (::inet_ntop(local.ss_family, address, text, sizeof text) == nullptr)
        return {};
    return text;
}

} // namespace duet::nsm
