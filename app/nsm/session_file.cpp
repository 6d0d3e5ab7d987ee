#include "nsm/session_file.hpp"

namespace duet::nsm {

std::filesystem::path session_file(const std::string& nsm_path) {
    return std::filesystem::path(nsm_path) / session_file_name;
}

} // namespace duet::nsm
