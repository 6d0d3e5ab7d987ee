// duet: the rehearsal application. With a window (the default) or without one (--headless); see
// arguments.cpp for the command line.
#include "arguments.hpp"
#include "headless.hpp"
#include "jack/memory_lock.hpp"
#ifdef DUET_WITH_WINDOW
#include "window_app.hpp"
#endif

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    using namespace duet::app;
    try {
        const Arguments args = Arguments::parse(argc, argv);
        if (args.has("--help") || args.has("-h")) {
            std::fputs(usage, stdout);
            return 0;
        }
        // Before any client starts: a page the kernel reclaimed and a process callback then
        // touches makes that callback wait for it, past its period.
        const duet::jack::MemoryLock memory = duet::jack::lock_memory();
        if (!memory.locked)
            std::fprintf(stderr, "duet: memory not locked in RAM: %s\n", memory.reason.c_str());
        if (args.has("--headless")) {
            if (memory.locked)
                std::printf("memory: locked in RAM\n");
            return run_headless(args);
        }
#ifdef DUET_WITH_WINDOW
        return run_window(args, argc, argv);
#else
        throw UsageError("this build of duet has no window (built without Qt): use --headless");
#endif
    } catch (const UsageError& e) {
        std::fprintf(stderr, "duet: %s\n\n%s", e.what(), usage);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "duet: %s\n", e.what());
        return 1;
    }
}
