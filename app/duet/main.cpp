// duet: the rehearsal application. With a window (the default) or without one (--headless); see
// arguments.cpp for the command line.
#include "arguments.hpp"
#include "headless.hpp"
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
        if (args.has("--headless"))
            return run_headless(args);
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
