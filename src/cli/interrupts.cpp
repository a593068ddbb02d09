#include "cli/interrupts.h"

#include "zeta/files.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace zeta::cli {

namespace {

CancelToken gToken;
std::atomic<int> gSignal{0};
std::atomic<bool> gWatched{false};

// Only lock-free atomics, unlink and _exit here: all async-signal-safe.
extern "C" void
onSignal(int signal)
{
    if (gWatched.load() && !gToken.cancelled()) {
        gSignal.store(signal);
        gToken.cancel();
        return;
    }
    if (const char* tmp = temporaryFileInProgress()) ::unlink(tmp);
    ::_exit(exitCodeOfSignal(signal));
}

} // namespace

void
installInterruptHandlers()
{
    static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
    struct sigaction action {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    // A parent may start zeta with them blocked, so none lands before this point; take them now.
    sigset_t both;
    sigemptyset(&both);
    sigaddset(&both, SIGINT);
    sigaddset(&both, SIGTERM);
    sigprocmask(SIG_UNBLOCK, &both, nullptr);
}

InterruptWatch::InterruptWatch() { gWatched.store(true); }

InterruptWatch::~InterruptWatch() { gWatched.store(false); }

const CancelToken&
interruptToken()
{
    return gToken;
}

int
interruptSignal()
{
    return gSignal.load();
}

} // namespace zeta::cli
