#pragma once
// Clean exits on SIGINT and SIGTERM: the handler only sets a flag, every loop of the runtime
// checks it between bounded waits, and the process then leaves its DDS entities in order.

namespace cotrack::runtime {

/// Installs the handler for SIGINT and SIGTERM (without SA_RESTART, so sleeps are cut short).
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived (or request_stop() was called).
bool stop_requested() noexcept;
/// The signal that asked to stop, 0 if none (or request_stop()).
int stop_signal() noexcept;
/// Sets the flag from code (tests; a process's own end conditions).
void request_stop() noexcept;
/// Clears the flag (tests).
void clear_stop() noexcept;

}  // namespace cotrack::runtime
