#include "nsm/capabilities.hpp"

namespace duet::nsm {

bool has_capability(std::string_view list, std::string_view capability) {
    while (!capability.empty() && capability.front() == ':')
        capability.remove_prefix(1);
    while (!capability.empty() && capability.back() == ':')
        capability.remove_suffix(1);
    if (capability.empty())
        return false;
    while (!list.empty()) {
        const auto colon = list.find(':');
        const auto name = list.substr(0, colon);
        if (name == capability)
            return true;
        if (colon == std::string_view::npos)
            break;
        list.remove_prefix(colon + 1);
    }
    return false;
}

} // namespace duet::nsm
