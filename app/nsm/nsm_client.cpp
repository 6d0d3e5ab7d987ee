#include "nsm/nsm_client.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <utility>

#include <lo/lo.h>
#include <unistd.h>

namespace duet::nsm {

namespace {

/// At most this many datagrams per poll(), so a flood cannot hold the caller.
constexpr int max_messages_per_poll = 4096;

/// The largest UDP payload.
constexpr std::size_t max_datagram = 65536;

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

} // namespace

/// The handlers of the manager's messages. Each is called only for its exact path and types.
struct Client::Callbacks {
    static void send(Client& client, const char* path, lo_message message) {
        std::size_t size = 0;
        void* bytes = lo_message_serialise(message, path, nullptr, &size);
        lo_message_free(message);
        if (bytes == nullptr)
            return;
        client.socket_->send({static_cast<const std::byte*>(bytes), size});
        std::free(bytes);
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

    static void announce_reply(Client& client, lo_arg** argv) {
        if (std::string_view(string_arg(argv[0])) != path::announce)
            return;
        client.server_message_ = string_arg(argv[1]);
        client.manager_name_ = string_arg(argv[2]);
        client.server_capabilities_ = string_arg(argv[3]);
        client.announce_error_.reset();
        client.announced_ = true;
        client.send_gui_state();
        client.send_dirty_state();
    }

    static void error_reply(Client& client, lo_arg** argv) {
        if (std::string_view(string_arg(argv[0])) != path::announce)
            return;
        client.announce_error_ = ServerError{int_arg(argv[1]), string_arg(argv[2])};
        client.announced_ = false;
    }

    static void open(Client& client, lo_arg** argv) {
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
    }

    static void save(Client& client, lo_arg**) {
        const Result result = run(
            [&] { return client.handlers_.save ? client.handlers_.save() : Result::success(); });
        if (result.ok) {
            // nsmd marks the client clean on a successful save reply; so do we.
            client.dirty_ = false;
            client.server_thinks_dirty_ = false;
        }
        reply(client, path::save, result, "Saved.");
    }

    template <std::function<void()> Handlers::*member>
    static void notify(Client& client, lo_arg**) {
        const auto& handler = client.handlers_.*member;
        if (handler) {
            try {
                handler();
            } catch (...) {
                // A notification has no reply to carry the failure; the application's problem.
            }
        }
    }

    /// Calls the handler of `path` if the message's types are exactly what it takes; anything
    /// else (unknown paths, wrong types, the GUI messages without ":optional-gui:") is ignored.
    static void dispatch(Client& client, std::string_view path, std::string_view types,
                         lo_arg** argv) {
        struct Route {
            const char* path;
            const char* types;
            void (*handle)(Client&, lo_arg**);
            bool needs_gui;
        };
        static constexpr Route routes[] = {
            {path::reply, "ssss", &announce_reply, false},
            {path::error, "sis", &error_reply, false},
            {path::open, "sss", &open, false},
            {path::save, "", &save, false},
            {path::session_is_loaded, "", &notify<&Handlers::session_is_loaded>, false},
            {path::show_optional_gui, "", &notify<&Handlers::show_gui>, true},
            {path::hide_optional_gui, "", &notify<&Handlers::hide_gui>, true},
        };
        for (const Route& route : routes) {
            if (path != route.path || types != route.types)
                continue;
            if (route.needs_gui && !has_capability(client.info_.capabilities, "optional-gui"))
                return;
            route.handle(client, argv);
            return;
        }
    }
};

std::optional<std::string> Client::url_from_environment() {
    const char* value = std::getenv("NSM_URL");
    if (value == nullptr || *value == '\0')
        return std::nullopt;
    return std::string(value);
}

Client::Client(const std::string& url, AnnounceInfo info, Handlers handlers)
    : info_(std::move(info)), handlers_(std::move(handlers)), url_(url),
      receive_buffer_(max_datagram) {
    const ServerUrl parsed = parse_server_url(url);
    socket_ = std::make_unique<ManagerSocket>(url, parsed.host, parsed.port);

    const int pid = info_.pid != 0 ? info_.pid : static_cast<int>(::getpid());
    lo_message announce = lo_message_new();
    lo_message_add_string(announce, info_.application_name.c_str());
    lo_message_add_string(announce, info_.capabilities.c_str());
    lo_message_add_string(announce, info_.executable_name.c_str());
    lo_message_add_int32(announce, api_version_major);
    lo_message_add_int32(announce, api_version_minor);
    lo_message_add_int32(announce, pid);
    std::size_t size = 0;
    void* bytes = lo_message_serialise(announce, path::announce, nullptr, &size);
    lo_message_free(announce);
    const bool sent =
        bytes != nullptr && socket_->send({static_cast<const std::byte*>(bytes), size});
    const std::string why = bytes == nullptr ? "cannot encode it" : std::strerror(errno);
    std::free(bytes);
    if (!sent)
        throw std::runtime_error("NSM: cannot send the announce to NSM_URL '" + url + "': " + why);
}

Client::~Client() = default;

void Client::poll() {
    for (int i = 0; i < max_messages_per_poll; ++i) {
        const auto size = socket_->receive(receive_buffer_);
        if (!size)
            break;
        int status = 0;
        lo_message message = lo_message_deserialise(receive_buffer_.data(), *size, &status);
        if (message == nullptr)
            continue; // not OSC, or a bundle: the manager sends neither
        // A message that deserialised has a valid path at the start of the datagram.
        const std::string_view path(reinterpret_cast<const char*>(receive_buffer_.data()));
        const char* types = lo_message_get_types(message);
        Callbacks::dispatch(*this, path, types != nullptr ? types : "",
                            lo_message_get_argv(message));
        lo_message_free(message);
    }
}

int Client::socket_fd() const {
    return socket_->fd();
}

int Client::port() const {
    return socket_->port();
}

std::string Client::local_address() const {
    return socket_->local_address();
}

std::size_t Client::foreign_datagrams() const {
    return socket_->foreign_datagrams();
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
