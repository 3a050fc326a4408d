#include "core/stop_signal.hpp"

#include <atomic>
#include <csignal>

#include <signal.h>
#include <unistd.h>

namespace frana {

namespace {

// Written by the handler, read by the run loop: a lock-free atomic is async-signal-safe.
std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free);
constexpr int no_signal = -1; // request_stop() without a signal

extern "C" void on_stop_signal(int sig) {
    if (requested.exchange(sig) != 0) {
        // Second signal: the default action now (terminate), as the user asked twice.
        std::signal(sig, SIG_DFL);
        std::raise(sig);
        return;
    }
    static constexpr char message[] = "\nfrana: stopping after the current step (checkpoint and "
                                      "outputs follow); signal again to stop at once\n";
    const ssize_t ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
    static_cast<void>(ignored);
}

} // namespace

void install_stop_handlers() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() {
    return requested.load() != 0;
}

int stop_signal() {
    const int s = requested.load();
    return s > 0 ? s : 0;
}

void request_stop() {
    int expected = 0;
    requested.compare_exchange_strong(expected, no_signal);
}

void clear_stop_request() {
    requested.store(0);
}

} // namespace frana
