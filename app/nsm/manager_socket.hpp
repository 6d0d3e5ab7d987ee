// The client's UDP socket to one NSM server, closed to everybody else. It is bound where the
// manager is (the loopback address when NSM_URL names this machine, otherwise the local address the
// kernel routes to the manager) and connected to the manager's address, so the kernel delivers
// only the manager's datagrams; every datagram's source is checked again when it is read, and one
// from anywhere else is dropped and counted. A session manager sends from the port it listens on
// (NSM_URL's), so its replies and requests all come from that one address.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <sys/socket.h>

namespace duet::nsm {

class ManagerSocket {
public:
    /// Resolves `host`:`port` (the first address getaddrinfo gives), opens a UDP socket of its
    /// family, binds it (loopback for a loopback manager, port chosen by the kernel) and connects
    /// it to the manager. Throws UrlError naming `url` if the host does not resolve, and
    /// std::runtime_error if the socket cannot be opened, bound or connected.
    ManagerSocket(const std::string& url, const std::string& host, std::uint16_t port);
    ~ManagerSocket();
    ManagerSocket(const ManagerSocket&) = delete;
    ManagerSocket& operator=(const ManagerSocket&) = delete;

    /// Reads one pending datagram into `buffer` without waiting. Returns its size if it came from
    /// the manager (0 for an empty datagram), nullopt if nothing was pending. A datagram from
    /// another source, or a receive error (an ICMP "port unreachable" from a manager that went
    /// away), is skipped and the next one read, so nullopt always means the socket is drained.
    std::optional<std::size_t> receive(std::span<std::byte> buffer);
    /// Sends one datagram to the manager. Returns false with errno set if it was not sent.
    bool send(std::span<const std::byte> datagram);

    int fd() const { return fd_; }
    /// The local UDP port.
    int port() const;
    /// The local address the socket is bound to, numeric ("127.0.0.1", "::1", "192.168.1.5").
    std::string local_address() const;
    /// How many datagrams from a source other than the manager were dropped.
    std::size_t foreign_datagrams() const { return foreign_datagrams_; }

private:
    int fd_ = -1;
    sockaddr_storage manager_{};
    socklen_t manager_length_ = 0;
    std::size_t foreign_datagrams_ = 0;
};

} // namespace duet::nsm
