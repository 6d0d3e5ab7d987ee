#pragma once

#include "arguments.hpp"
#include "engine/rehearsal.hpp"

namespace duet::app {

/// How the command line asks sessions to be opened (--server, --backend, --no-start-server,
/// --name-suffix).
engine::RehearsalOptions rehearsal_options(const Arguments& args);

/// duet --headless: opens the session or the demo, plays it as the options say and exits;
/// returns the exit status. Throws UsageError, or what opening the session throws.
int run_headless(const Arguments& args);

} // namespace duet::app
