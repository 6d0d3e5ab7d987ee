#include "nsm/nsm_client.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <utility>

#include <lo/lo.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace duet::nsm {

namespace {

/// At most this many datagrams per poll(), so a flood cannot hold the caller.
constexpr int max_messages_per_poll = 4096;

/// liblo reports malformed datagrams here; they are dropped, and nothing is printed.
void ignore_error(int, const char*, const char*) {}

void resolve_or_throw(const std::string& url, const ServerUrl& parsed) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const std::string port = std::to_string(parsed.port);
    const int status = ::getaddrinfo(parsed.host.c_str(), port.c_str(), &hints, &found);
    if (status != 0)
        throw UrlError("bad NSM_URL '" + url + "': cannot resolve host '" + parsed.host +
                       "': " + ::gai_strerror(status));
    ::freeaddrinfo(found);
}

// liblo's argument pointers point into the datagram, 4-byte aligned, while lo_arg is a union with
// 8-byte members: read them through byte pointers, never through lo_arg's members.
const char* string_arg(const lo_arg* argument) {
    return reinterpret_cast<const char*>(argument);
}

std::int32_t int_arg(const lo_arg* argument) {
    std::int32_t value = 0;
    std::memcpy(&value, argument, sizeof value);
    return value;
}

bool readable(int fd) {
    pollfd entry{fd, POLLIN, 0};
    return ::poll(&entry, 1, 0) > 0 && (entry.revents & POLLIN) != 0;
}

} // namespace

/// The liblo method handlers; each returns 0 (handled) so no later method sees the message.
struct Client::Callbacks {
    static Client& self(void* data) { return *static_cast<Client*>(data); }

    static void send(Client& client, const char* path, lo_message message) {
        lo_send_message_from(static_cast<lo_address>(client.address_),
                             static_cast<lo_server>(client.server_), path, message);
        lo_message_free(message);
    }

    static void reply(Client& client, const char* request, const Result& result,
                      const char* success_text) {
        lo_message message = lo_message_new();
        lo_message_add_string(message, request);
        if (result.ok) {
            lo_message_add_string(message, success_text);
            send(client, path::reply, message);
        } else {
            lo_message_add_int32(message, static_cast<int>(result.code));
            lo_message_add_string(message, result.error.c_str());
            send(client, path::error, message);
        }
    }

    template <typename Handler>
    static Result run(Handler&& handler) {
        try {
            return handler();
        } catch (const std::exception& e) {
            return Result::failure(e.what());
        } catch (...) {
            return Result::failure("unknown error");
        }
    }

    static int announce_reply(const char*, const char*, lo_arg** argv, int, lo_message,
                              void* data) {
        Client& client = self(data);
        if (std::string_view(string_arg(argv[0])) != path::announce)
            return 0;
        client.server_message_ = string_arg(argv[1]);
        client.manager_name_ = string_arg(argv[2]);
        client.server_capabilities_ = string_arg(argv[3]);
        client.announce_error_.reset();
        client.announced_ = true;
        client.send_gui_state();
        client.send_dirty_state();
        return 0;
    }

    static int error_reply(const char*, const char*, lo_arg** argv, int, lo_message, void* data) {
        Client& client = self(data);
        if (std::string_view(string_arg(argv[0])) != path::announce)
            return 0;
        client.announce_error_ = ServerError{int_arg(argv[1]), string_arg(argv[2])};
        client.announced_ = false;
        return 0;
    }

    static int open(const char*, const char*, lo_arg** argv, int, lo_message, void* data) {
        Client& client = self(data);
        const std::string project_path = string_arg(argv[0]);
        const std::string display_name = string_arg(argv[1]);
        const std::string client_id = string_arg(argv[2]);
        const Result result = run([&] {
            return client.handlers_.open
                       ? client.handlers_.open(project_path, display_name, client_id)
                       : Result::success();
        });
        if (result.ok) {
            client.session_path_ = project_path;
            client.display_name_ = display_name;
            client.client_id_ = client_id;
        }
        reply(client, path::open, result, "Opened.");
        return 0;
    }

    static int save(const char*, const char*, lo_arg**, int, lo_message, void* data) {
        Client& client = self(data);
        const Result result = run(
            [&] { return client.handlers_.save ? client.handlers_.save() : Result::success(); });
        if (result.ok) {
            // nsmd marks the client clean on a successful save reply; so do we.
            client.dirty_ = false;
            client.server_thinks_dirty_ = false;
        }
        reply(client, path::save, result, "Saved.");
        return 0;
    }

    template <std::function<void()> Handlers::*member>
    static int notify(const char*, const char*, lo_arg**, int, lo_message, void* data) {
        Client& client = self(data);
        const auto& handler = client.handlers_.*member;
        if (handler) {
            try {
                handler();
            } catch (...) {
                // A notification has no reply to carry the failure; the application's problem.
            }
        }
        return 0;
    }

    static int ignore(const char*, const char*, lo_arg**, int, lo_message, void*) { return 0; }
};

std::optional<std::string> Client::url_from_environment() {
    const char* value = std::getenv("NSM_URL");
    if (value == nullptr || *value == '\0')
        return std::nullopt;
    return std::string(value);
}

Client::Client(const std::string& url, AnnounceInfo info, Handlers handlers)
    : info_(std::move(info)), handlers_(std::move(handlers)), url_(url) {
    const ServerUrl parsed = parse_server_url(url);
    resolve_or_throw(url, parsed);

    const std::string port = std::to_string(parsed.port);
    lo_address address = lo_address_new_with_proto(LO_UDP, parsed.host.c_str(), port.c_str());
    if (address == nullptr)
        throw UrlError("bad NSM_URL '" + url + "': liblo cannot use the address");
    lo_server server = lo_server_new_with_proto(nullptr, LO_UDP, ignore_error);
    if (server == nullptr) {
        lo_address_free(address);
        throw std::runtime_error("NSM: cannot open a UDP OSC server for NSM_URL '" + url + "'");
    }
    address_ = address;
    server_ = server;

    // Exact type specs first; liblo only calls a method whose types match. The catch-all last
    // swallows everything else (unknown paths, wrong types) so nothing is left unhandled.
    lo_server_add_method(server, path::reply, "ssss", &Callbacks::announce_reply, this);
    lo_server_add_method(server, path::error, "sis", &Callbacks::error_reply, this);
    lo_server_add_method(server, path::open, "sss", &Callbacks::open, this);
    lo_server_add_method(server, path::save, "", &Callbacks::save, this);
    lo_server_add_method(server, path::session_is_loaded, "",
                         &Callbacks::notify<&Handlers::session_is_loaded>, this);
    if (has_capability(info_.capabilities, "optional-gui")) {
        lo_server_add_method(server, path::show_optional_gui, "",
                             &Callbacks::notify<&Handlers::show_gui>, this);
        lo_server_add_method(server, path::hide_optional_gui, "",
                             &Callbacks::notify<&Handlers::hide_gui>, this);
    }
    lo_server_add_method(server, nullptr, nullptr, &Callbacks::ignore, this);

    const int pid = info_.pid != 0 ? info_.pid : static_cast<int>(::getpid());
    lo_message announce = lo_message_new();
    lo_message_add_string(announce, info_.application_name.c_str());
    lo_message_add_string(announce, info_.capabilities.c_str());
    lo_message_add_string(announce, info_.executable_name.c_str());
    lo_message_add_int32(announce, api_version_major);
    lo_message_add_int32(announce, api_version_minor);
    lo_message_add_int32(announce, pid);
    const int sent = lo_send_message_from(address, server, path::announce, announce);
    lo_message_free(announce);
    if (sent < 0) {
        const char* reason = lo_address_errstr(address);
        const std::string why = reason != nullptr ? reason : "unknown error";
        lo_server_free(server);
        lo_address_free(address);
        throw std::runtime_error("NSM: cannot send the announce to NSM_URL '" + url + "': " + why);
    }
}

Client::~Client() {
    lo_server_free(static_cast<lo_server>(server_));
    lo_address_free(static_cast<lo_address>(address_));
}

void Client::poll() {
    auto* server = static_cast<lo_server>(server_);
    const int fd = lo_server_get_socket_fd(server);
    for (int i = 0; i < max_messages_per_poll; ++i) {
        // > 0: a message was handled; < 0: a malformed datagram was dropped; 0: nothing was
        // handled, which an empty datagram also gives, so look at the socket before stopping.
        if (lo_server_recv_noblock(server, 0) == 0 && !readable(fd))
            break;
    }
}

int Client::socket_fd() const {
    return lo_server_get_socket_fd(static_cast<lo_server>(server_));
}

int Client::port() const {
    return lo_server_get_port(static_cast<lo_server>(server_));
}

void Client::set_dirty(bool dirty) {
    dirty_ = dirty;
    send_dirty_state();
}

void Client::send_dirty_state() {
    if (!announced_ || !has_capability(info_.capabilities, "dirty") ||
        dirty_ == server_thinks_dirty_)
        return;
    Callbacks::send(*this, dirty_ ? path::is_dirty : path::is_clean, lo_message_new());
    server_thinks_dirty_ = dirty_;
}

void Client::message(int priority, const std::string& text) {
    if (!announced_ || !has_capability(info_.capabilities, "message"))
        return;
    lo_message message = lo_message_new();
    lo_message_add_int32(message, std::clamp(priority, 0, 3));
    lo_message_add_string(message, text.c_str());
    Callbacks::send(*this, path::message, message);
}

void Client::progress(float fraction) {
    if (!announced_ || !has_capability(info_.capabilities, "progress"))
        return;
    // NaN compares false both ways; send it as 0.
    const float clamped = fraction >= 0.0f ? std::min(fraction, 1.0f) : 0.0f;
    lo_message message = lo_message_new();
    lo_message_add_float(message, clamped);
    Callbacks::send(*this, path::progress, message);
}

void Client::set_gui_visible(bool visible) {
    gui_visible_ = visible;
    send_gui_state();
}

void Client::send_gui_state() {
    if (!announced_ || !has_capability(info_.capabilities, "optional-gui") ||
        gui_state_sent_ == gui_visible_)
        return;
    Callbacks::send(*this, gui_visible_ ? path::gui_is_shown : path::gui_is_hidden,
                    lo_message_new());
    gui_state_sent_ = gui_visible_;
}

} // namespace duet::nsm
