#pragma once

namespace duet::app {

/// Locks duet's memory in RAM before its JACK clients start (jack::lock_memory), once the command
/// line and the session have been accepted; says on stderr when it cannot.
void lock_memory_before_the_clients();

} // namespace duet::app
