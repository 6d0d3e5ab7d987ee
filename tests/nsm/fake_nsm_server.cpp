#include "fake_nsm_server.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace duet::nsm::test {

namespace {

void ignore_error(int, const char*, const char*) {}

lo_address client_address(int client_port) {
    const std::string port = std::to_string(client_port);
    return lo_address_new_with_proto(LO_UDP, "127.0.0.1", port.c_str());
}

} // namespace

FakeNsmServer::FakeNsmServer() {
    server_ = lo_server_new_with_proto(nullptr, LO_UDP, ignore_error);
    if (server_ == nullptr)
        throw std::runtime_error("fake NSM server: cannot open a UDP port");
    lo_server_add_method(server_, nullptr, nullptr, &FakeNsmServer::record, this);
}

FakeNsmServer::~FakeNsmServer() {
    lo_server_free(server_);
}

int FakeNsmServer::port() const {
    return lo_server_get_port(server_);
}

std::string FakeNsmServer::url() const {
    return "osc.udp://127.0.0.1:" + std::to_string(port()) + "/";
}

void FakeNsmServer::poll() {
    for (int i = 0; i < 10000; ++i)
        if (lo_server_recv_noblock(server_, 0) == 0)
            break;
}

int FakeNsmServer::count(const std::string& path) const {
    int n = 0;
    for (const auto& message : received_)
        n += message.path == path ? 1 : 0;
    return n;
}

std::vector<std::string> FakeNsmServer::paths_after(std::size_t skip) const {
    std::vector<std::string> paths;
    for (std::size_t i = skip; i < received_.size(); ++i)
        paths.push_back(received_[i].path);
    return paths;
}

int FakeNsmServer::record(const char* path, const char* types, lo_arg** argv, int argc,
                          lo_message message, void* data) {
    auto& self = *static_cast<FakeNsmServer*>(data);
    Received received{path, types, {}, 0};
    for (int i = 0; i < argc; ++i) {
        switch (types[i]) {
        // The arguments are 4-byte aligned inside the datagram, lo_arg needs 8: copy bytes.
        case 'i': {
            std::int32_t value = 0;
            std::memcpy(&value, argv[i], sizeof value);
            received.args.emplace_back(value);
            break;
        }
        case 'f': {
            float value = 0;
            std::memcpy(&value, argv[i], sizeof value);
            received.args.emplace_back(value);
            break;
        }
        case 's':
            received.args.emplace_back(std::string(reinterpret_cast<const char*>(argv[i])));
            break;
        default:
            received.args.emplace_back(std::string("<other>"));
        }
    }
    if (lo_address source = lo_message_get_source(message))
        received.source_port = std::stoi(lo_address_get_port(source));
    self.received_.push_back(std::move(received));
    return 0;
}

void FakeNsmServer::send(int client_port, const char* path, lo_message message) {
    lo_address target = client_address(client_port);
    lo_send_message_from(target, server_, path, message);
    lo_address_free(target);
    lo_message_free(message);
}

void FakeNsmServer::reply_announce(int client_port, const std::string& message,
                                   const std::string& manager, const std::string& capabilities) {
    lo_message reply = lo_message_new();
    lo_message_add_string(reply, "/nsm/server/announce");
    lo_message_add_string(reply, message.c_str());
    lo_message_add_string(reply, manager.c_str());
    lo_message_add_string(reply, capabilities.c_str());
    send(client_port, "/reply", reply);
}

void FakeNsmServer::open(int client_port, const std::string& path, const std::string& display_name,
                         const std::string& client_id) {
    lo_message request = lo_message_new();
    lo_message_add_string(request, path.c_str());
    lo_message_add_string(request, display_name.c_str());
    lo_message_add_string(request, client_id.c_str());
    send(client_port, "/nsm/client/open", request);
}

void FakeNsmServer::send_empty(int client_port, const char* path) {
    send(client_port, path, lo_message_new());
}

namespace {

void send_from(int fd, int port, const std::string& bytes) {
    sockaddr_in target{};
    target.sin_family = AF_INET;
    target.sin_port = htons(static_cast<std::uint16_t>(port));
    target.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const auto sent = ::sendto(fd, bytes.data(), bytes.size(), 0,
                               reinterpret_cast<const sockaddr*>(&target), sizeof target);
    if (sent != static_cast<ssize_t>(bytes.size()))
        throw std::runtime_error("cannot send a UDP datagram");
}

} // namespace

void FakeNsmServer::send_raw(int client_port, const std::string& bytes) {
    send_from(lo_server_get_socket_fd(server_), client_port, bytes);
}

void send_datagram(int port, const std::string& bytes) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0)
        throw std::runtime_error("cannot open a UDP socket");
    try {
        send_from(fd, port, bytes);
    } catch (...) {
        ::close(fd);
        throw;
    }
    ::close(fd);
}

} // namespace duet::nsm::test
