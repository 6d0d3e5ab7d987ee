// A fake NSM server for the tests: a liblo UDP server on a loopback port that records every
// message it receives and sends server-to-client messages from its own socket, as nsmd does.
// Polled from the test thread (no thread of its own).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <lo/lo.h>

namespace duet::nsm::test {

/// One argument of a received message.
using Argument = std::variant<int, float, std::string>;

/// One message the fake server received.
struct Received {
    std::string path;
    std::string types;
    std::vector<Argument> args;
    int source_port = 0; ///< The UDP port it was sent from.
};

class FakeNsmServer {
public:
    FakeNsmServer();
    ~FakeNsmServer();
    FakeNsmServer(const FakeNsmServer&) = delete;
    FakeNsmServer& operator=(const FakeNsmServer&) = delete;

    /// The NSM_URL of this server: osc.udp://127.0.0.1:PORT/.
    std::string url() const;
    int port() const;

    /// Records every pending message, without waiting.
    void poll();
    /// Everything received so far, oldest first.
    const std::vector<Received>& received() const { return received_; }
    /// How many received messages have `path`.
    int count(const std::string& path) const;
    /// The paths received after the first `skip` messages, in order.
    std::vector<std::string> paths_after(std::size_t skip) const;

    /// Sends `message` (freed here) to `path` at 127.0.0.1:client_port from the server's socket.
    void send(int client_port, const char* path, lo_message message);
    /// /reply "/nsm/server/announce" s:message s:manager s:capabilities.
    void reply_announce(int client_port, const std::string& message, const std::string& manager,
                        const std::string& capabilities);
    /// /nsm/client/open s:path s:display_name s:client_id.
    void open(int client_port, const std::string& path, const std::string& display_name,
              const std::string& client_id);
    /// A message with no arguments (save, session_is_loaded, show/hide_optional_gui).
    void send_empty(int client_port, const char* path);
    /// Sends raw bytes as one UDP datagram to 127.0.0.1:client_port from the server's socket.
    void send_raw(int client_port, const std::string& bytes);

private:
    static int record(const char* path, const char* types, lo_arg** argv, int argc,
                      lo_message message, void* data);

    lo_server server_ = nullptr;
    std::vector<Received> received_;
};

/// Sends raw bytes as one UDP datagram to 127.0.0.1:port from a fresh socket: a stranger, not the
/// session manager.
void send_datagram(int port, const std::string& bytes);

} // namespace duet::nsm::test
