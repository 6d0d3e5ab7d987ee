// An NSM (Non/New Session Manager) client over liblo: announces the application to the session
// manager named by NSM_URL, answers its open/save requests through the application's handlers, and
// reports dirtiness, status messages and progress. No thread of its own: the caller polls it.
//
// Session data convention (see session_file.hpp): the path given by /nsm/client/open is used as a
// directory that the application creates; Duet keeps its session at `path/session.json`.
#pragma once

#include "nsm/capabilities.hpp"
#include "nsm/manager_socket.hpp"
#include "nsm/protocol.hpp"
#include "nsm/server_url.hpp"
#include "nsm/session_file.hpp"

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace duet::nsm {

/// What the client tells the server in /nsm/server/announce.
struct AnnounceInfo {
    /// The application's name; also the JACK client name it would use outside NSM.
    std::string application_name = "Duet";
    /// Colon-separated client capabilities. ":dirty:" enables set_dirty(), ":message:" enables
    /// message(), ":progress:" enables progress(), ":optional-gui:" the GUI messages; the
    /// application may add ":switch:" if it can take several open requests without restarting.
    std::string capabilities = ":dirty:message:";
    /// The name the program was launched with (argv[0]).
    std::string executable_name;
    /// The process id to announce; 0 means this process's id.
    int pid = 0;
};

/// The outcome of an open or save handler.
struct Result {
    bool ok = true;                      ///< Whether the request was carried out.
    std::string error;                   ///< On failure: why, suitable to show to the user.
    ErrorCode code = ErrorCode::general; ///< On failure: the NSM error code to reply with.

    /// A success.
    static Result success() { return {}; }
    /// A failure with a message and an NSM error code.
    static Result failure(std::string message, ErrorCode code = ErrorCode::general) {
        return {false, std::move(message), code};
    }
};

/// The application's side of the protocol. Every handler runs on the thread calling poll(). An
/// empty handler means there is nothing to do: open and save then succeed. A handler that throws
/// is answered like a failure with ErrorCode::general and the exception's message. A handler may
/// call the Client's senders (set_dirty(), message(), progress(), ...) but must not destroy it.
struct Handlers {
    /// /nsm/client/open: open (or create) the project for `path` (see session_file()), register
    /// JACK clients under `client_id`, show `display_name` to the user. The client replies
    /// /reply "/nsm/client/open" on success, /error "/nsm/client/open" code message otherwise.
    /// With ":switch:" it may come again to switch projects.
    std::function<Result(const std::string& path, const std::string& display_name,
                         const std::string& client_id)>
        open;
    /// /nsm/client/save: save the current project at its path. Replied like open. A successful
    /// save also marks the client clean (the server does the same on its side).
    std::function<Result()> save;
    /// /nsm/client/session_is_loaded: every client of the session has been opened. No reply.
    std::function<void()> session_is_loaded;
    /// /nsm/client/show_optional_gui (only with ":optional-gui:"): show the GUI, then call
    /// Client::set_gui_visible(true).
    std::function<void()> show_gui;
    /// /nsm/client/hide_optional_gui (only with ":optional-gui:"): hide the GUI, then call
    /// Client::set_gui_visible(false).
    std::function<void()> hide_gui;
};

/// An /error reply from the server.
struct ServerError {
    int code = 0;        ///< The server's error code (e.g. ErrorCode::incompatible_api).
    std::string message; ///< The server's explanation.
};

/// A client of one NSM server. Not thread-safe: construct it, poll() it and call its other
/// members from one thread (the GUI thread); the handlers run there, inside poll(). Only the
/// session manager commands it: its socket is bound where the manager is (loopback for a local
/// NSM_URL) and hears nobody but the manager's address (see ManagerSocket). Malformed input
/// (unknown paths, wrong argument types, bytes that are not OSC) is ignored.
class Client {
public:
    /// The server URL from the environment variable NSM_URL, or nullopt if it is unset or empty.
    /// The URL is not checked here; the constructor does that.
    static std::optional<std::string> url_from_environment();

    /// Opens a UDP socket on a free port, bound where the manager is and connected to it, and
    /// sends from it
    /// /nsm/server/announce s:application_name s:capabilities s:executable_name
    /// i:api_version_major i:api_version_minor i:pid to `url`, so that the replies come back to
    /// it. Throws UrlError (a std::runtime_error naming the URL) if `url` is not an osc.udp URL
    /// or its host does not resolve, and std::runtime_error if the socket cannot be opened or the
    /// announce cannot be sent.
    Client(const std::string& url, AnnounceInfo info, Handlers handlers);
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;
    Client(Client&&) = delete;
    Client& operator=(Client&&) = delete;

    /// Handles every message already received (bounded to a few thousand per call, so a flood
    /// cannot hold the caller), without waiting; the handlers run inside this call.
    void poll();
    /// The socket the client receives on, to wait for readability (e.g. a QSocketNotifier) before
    /// calling poll().
    int socket_fd() const;
    /// The UDP port the client receives on.
    int port() const;
    /// The local address the client receives on ("127.0.0.1" for a manager on this machine).
    std::string local_address() const;
    /// How many datagrams from anywhere but the manager were dropped unread.
    std::size_t foreign_datagrams() const;
    /// The NSM server URL given to the constructor.
    const std::string& url() const { return url_; }

    /// Whether the server has accepted the announce (/reply "/nsm/server/announce"): the
    /// application is under session management.
    bool announced() const { return announced_; }
    /// The server's /error to the announce, if it refused the client.
    const std::optional<ServerError>& announce_error() const { return announce_error_; }
    /// The server's welcome message from its announce reply; empty before.
    const std::string& server_message() const { return server_message_; }
    /// The session manager's name from its announce reply (e.g. "New Session Manager").
    const std::string& manager_name() const { return manager_name_; }
    /// The server's colon-separated capabilities from its announce reply.
    const std::string& server_capabilities() const { return server_capabilities_; }
    /// The capabilities this client announced.
    const std::string& capabilities() const { return info_.capabilities; }

    /// The path of the last successful open; empty before.
    const std::string& session_path() const { return session_path_; }
    /// The display name of the last successful open.
    const std::string& display_name() const { return display_name_; }
    /// The client id of the last successful open (the JACK client name to use).
    const std::string& client_id() const { return client_id_; }

    /// Records whether the application has unsaved changes. With ":dirty:" announced and the
    /// server's announce reply received, sends /nsm/client/is_dirty or /nsm/client/is_clean when
    /// the state differs from what the server was last told (the server starts out assuming
    /// clean); a state set before the reply is sent with it.
    void set_dirty(bool dirty);
    /// The state last given to set_dirty() (or cleared by a successful save).
    bool dirty() const { return dirty_; }
    /// Sends /nsm/client/message i:priority s:text if ":message:" was announced and the server
    /// has replied to the announce; otherwise does nothing. `priority` is clamped to 0..3 (3 is
    /// the most important).
    void message(int priority, const std::string& text);
    /// Sends /nsm/client/progress f:fraction if ":progress:" was announced and the server has
    /// replied to the announce; `fraction` is clamped to 0..1 (1 is done).
    void progress(float fraction);
    /// Records whether the optional GUI is visible. With ":optional-gui:" announced, sends
    /// /nsm/client/gui_is_shown or gui_is_hidden when it changes after the announce reply, and
    /// the current state right after that reply (the spec requires the initial state).
    void set_gui_visible(bool visible);

private:
    struct Callbacks;

    void send_dirty_state();
    void send_gui_state();

    AnnounceInfo info_;
    Handlers handlers_;
    std::string url_;
    std::unique_ptr<ManagerSocket> socket_;
    std::vector<std::byte> receive_buffer_;

    bool announced_ = false;
    std::optional<ServerError> announce_error_;
    std::string server_message_;
    std::string manager_name_;
    std::string server_capabilities_;

    std::string session_path_;
    std::string display_name_;
    std::string client_id_;

    bool dirty_ = false;
    bool server_thinks_dirty_ = false;
    bool gui_visible_ = false;
    std::optional<bool> gui_state_sent_;
};

} // namespace duet::nsm
