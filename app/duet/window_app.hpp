#pragma once

#include "arguments.hpp"

namespace duet::app {

/// duet with its window: opens the session the arguments name (a file, the demo, or a new
/// session), or, under a session manager (NSM_URL), waits for the manager to open one; runs the
/// Qt event loop and returns its exit status. With --screenshot FILE it runs --seconds (default
/// 3), writes a PNG of the window and exits. Throws UsageError.
int run_window(const Arguments& args, int argc, char** argv);

} // namespace duet::app
