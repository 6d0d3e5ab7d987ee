// jack::lock_memory: in a child process (the lock is the whole process's), the pages touched
// after it are locked, or it says why it did not lock.
#include "jack/memory_lock.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

namespace duet::jack {
namespace {

/// VmLck of /proc/self/status, KiB (-1 when absent).
long locked_kib() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmLck:", 0) == 0)
            return std::strtol(line.c_str() + 6, nullptr, 10);
    return -1;
}

bool may_lock() {
    rlimit limit{};
    return geteuid() == 0 ||
           (getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY);
}

TEST(MemoryLock, LocksThePagesTouchedAfterItOrSaysWhyNot) {
    EXPECT_EXIT(
        {
            const MemoryLock lock = lock_memory();
            if (!may_lock())
                std::exit(!lock.locked && !lock.reason.empty() ? 0 : 1);
            if (!lock.locked)
                std::exit(2);
            const long before = locked_kib();
            // 8 MiB touched after the lock: locked as they are touched (MCL_FUTURE, MCL_ONFAULT).
            constexpr std::size_t size = 8u << 20;
            auto* block = static_cast<char*>(std::malloc(size));
            std::memset(block, 1, size);
            const long after = locked_kib();
            std::free(block);
            std::exit(before > 0 && after - before >= 7 * 1024 ? 0 : 3);
        },
        ::testing::ExitedWithCode(0), "");
}

} // namespace
} // namespace duet::jack
