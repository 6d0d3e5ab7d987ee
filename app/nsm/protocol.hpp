// The constants of the NSM OSC protocol (API 1.1): the version the client announces, the error
// codes of /error replies, and the OSC paths.
#pragma once

namespace duet::nsm {

/// The NSM API version this client implements and sends in /nsm/server/announce.
inline constexpr int api_version_major = 1;
/// The minor part of the NSM API version (API 1.1.x).
inline constexpr int api_version_minor = 1;

/// The error codes of the NSM API, sent as the integer of an /error reply.
enum class ErrorCode : int {
    general = -1,          ///< ERR_GENERAL: any other failure.
    incompatible_api = -2, ///< ERR_INCOMPATIBLE_API (server to client, on announce).
    blacklisted = -3,      ///< ERR_BLACKLISTED (server to client, on announce).
    launch_failed = -4,    ///< ERR_LAUNCH_FAILED.
    no_such_file = -5,     ///< ERR_NO_SUCH_FILE.
    no_session_open = -6,  ///< ERR_NO_SESSION_OPEN.
    unsaved_changes = -7,  ///< ERR_UNSAVED_CHANGES: unsaved changes would be lost.
    not_now = -8,          ///< ERR_NOT_NOW: the operation cannot be completed at this time.
    bad_project = -9,      ///< ERR_BAD_PROJECT: an existing project was found to be corrupt.
    create_failed = -10,   ///< ERR_CREATE_FAILED: a new project could not be created.
};

/// OSC paths of the protocol.
namespace path {
inline constexpr const char* announce = "/nsm/server/announce";
inline constexpr const char* reply = "/reply";
inline constexpr const char* error = "/error";
inline constexpr const char* open = "/nsm/client/open";
inline constexpr const char* save = "/nsm/client/save";
inline constexpr const char* session_is_loaded = "/nsm/client/session_is_loaded";
inline constexpr const char* show_optional_gui = "/nsm/client/show_optional_gui";
inline constexpr const char* hide_optional_gui = "/nsm/client/hide_optional_gui";
inline constexpr const char* gui_is_shown = "/nsm/client/gui_is_shown";
inline constexpr const char* gui_is_hidden = "/nsm/client/gui_is_hidden";
inline constexpr const char* is_dirty = "/nsm/client/is_dirty";
inline constexpr const char* is_clean = "/nsm/client/is_clean";
inline constexpr const char* message = "/nsm/client/message";
inline constexpr const char* progress = "/nsm/client/progress";
} // namespace path

} // namespace duet::nsm
