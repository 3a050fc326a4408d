#pragma once
// Clean stops on SIGINT and SIGTERM (Ctrl-C, `kill`, a cluster's time limit). The first signal
// only records a request: the run finishes its current step, writes a checkpoint and its
// outputs and exits with exit_code::stopped. A second signal stops the process at once with
// the signal's default action; every output is written to a temporary name and renamed, so
// files on disk are then either the previous complete version or the new one.
namespace frana {

/// Installs the handlers for SIGINT and SIGTERM (idempotent). System calls interrupted by the
/// first signal are restarted (SA_RESTART), so a write in progress is not cut by it.
void install_stop_handlers();

/// True once a first SIGINT or SIGTERM has arrived (or request_stop() was called).
[[nodiscard]] bool stop_requested();

/// The signal that asked for the stop (SIGINT, SIGTERM), 0 if none or request_stop().
[[nodiscard]] int stop_signal();

/// Asks for a stop as a first signal would, without a signal (tests, embedding code).
void request_stop();

/// Forgets a stop request (tests run several simulations in one process).
void clear_stop_request();

} // namespace frana
