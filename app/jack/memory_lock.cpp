#include "jack/memory_lock.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

namespace duet::jack {

MemoryLock lock_memory() noexcept {
    MemoryLock result;
    try {
        rlimit limit{};
        if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0) {
            result.reason =
                std::string("cannot read the memory-lock limit: ") + std::strerror(errno);
            return result;
        }
        if (geteuid() != 0 && limit.rlim_cur != RLIM_INFINITY) {
            result.reason = "the memory-lock limit is " + std::to_string(limit.rlim_cur / 1024) +
                            " KiB (`ulimit -l`); in the audio group it is unlimited "
                            "(/etc/security/limits.d/audio.conf)";
            return result;
        }
        if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0) {
            result.reason = std::string("mlockall: ") + std::strerror(errno);
            return result;
        }
        result.locked = true;
    } catch (...) { // std::string's allocation
        result.reason = "out of memory";
    }
    return result;
}

} // namespace duet::jack
