// Where Duet keeps its data inside an NSM session.
#pragma once

#include <filesystem>
#include <string>

namespace duet::nsm {

/// The file name of Duet's session inside the directory NSM assigns it.
inline constexpr const char* session_file_name = "session.json";

/// Duet's session file for the path given by /nsm/client/open. NSM hands each client a path prefix
/// (`<session dir>/<client_name>.<ID>`) and creates nothing there. Duet uses it as a directory:
/// the application creates the directory `nsm_path` itself (on open, if missing) and stores its
/// session at `nsm_path/session.json`, with any other files (takes, recordings) next to it in the
/// same directory and never named after the client ID, so the folder can be moved by hand to
/// another instance. A trailing '/' on `nsm_path` is allowed. Pure path arithmetic: touches no
/// file.
std::filesystem::path session_file(const std::string& nsm_path);

} // namespace duet::nsm
