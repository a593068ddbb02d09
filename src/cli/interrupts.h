#pragma once
/// @file interrupts.h
/// @brief SIGINT and SIGTERM: a render stops cleanly and zeta exits 128 + the signal (130,
/// 143); nothing partial is ever left, temporary files included.

#include "zeta/control.h"

namespace zeta::cli {

/// @brief At startup: from then on SIGINT and SIGTERM end zeta with 128 + the signal, first
/// removing the temporary file an atomic write has in progress, unless an InterruptWatch lives.
void installInterruptHandlers();

/// @brief While one lives, the first SIGINT or SIGTERM raises interruptToken() instead, so
/// the render watching it stops at its next check and the command exits cleanly; a second
/// signal ends the process at once (as without a watch).
class InterruptWatch {
public:
    InterruptWatch();
    ~InterruptWatch();
    InterruptWatch(const InterruptWatch&) = delete;
    InterruptWatch& operator=(const InterruptWatch&) = delete;
};

/// The token the signals raise, for the RenderControl of what an InterruptWatch guards.
const CancelToken& interruptToken();

/// The signal received (SIGINT or SIGTERM), or 0.
int interruptSignal();

/// The exit code of a command stopped by @a signal: 128 + signal, as a shell reports it.
constexpr int
exitCodeOfSignal(int signal)
{
    return 128 + signal;
}

} // namespace zeta::cli
