#include "memory.hpp"

#include "jack/memory_lock.hpp"

#include <cstdio>

namespace duet::app {

void lock_memory_before_the_clients() {
    // A page the kernel reclaimed and a process callback then touches makes that callback wait
    // for it, past its period.
    const jack::MemoryLock memory = jack::lock_memory();
    if (!memory.locked)
        std::fprintf(stderr, "duet: memory not locked in RAM: %s\n", memory.reason.c_str());
}

} // namespace duet::app
