// Capability strings of the NSM protocol: colon-separated names such as ":dirty:message:".
#pragma once

#include <string_view>

namespace duet::nsm {

/// Whether the colon-separated capability list `list` (e.g. ":dirty:switch:") names `capability`.
/// `capability` may be given bare ("dirty") or in colons (":dirty:"). Whole names only: ":dirty:"
/// does not hold "dir". Any bytes are accepted; an empty name is never held.
bool has_capability(std::string_view list, std::string_view capability);

} // namespace duet::nsm
