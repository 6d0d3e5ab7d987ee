#pragma once

#include <string>

namespace duet::jack {

/// Whether the process's memory is locked in RAM, and if not, why.
struct MemoryLock {
    bool locked = false;
    std::string reason; ///< why not, when not
};

/// Keeps every page the process has touched or will touch in RAM (mlockall with MCL_ONFAULT: a
/// page is locked when it is first touched, nothing is read in ahead), as real-time audio programs
/// do (jackd, Ardour). Without it the kernel may reclaim a page that a process callback then
/// touches, and the callback waits for it, past its period. Locks only where the memory-lock limit
/// allows it to stay locked (root, or RLIMIT_MEMLOCK unlimited, as Debian's jackd2 package sets
/// for the audio group): under a finite limit, allocations past it would fail instead. Once per
/// process, before the clients start.
MemoryLock lock_memory() noexcept;

} // namespace duet::jack
