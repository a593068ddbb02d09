#include "cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace zeta::cli {

namespace {

constexpr int kBarWidth = 40;

} // namespace

ProgressBar::ProgressBar(std::chrono::milliseconds lineInterval)
    : mTerminal(::isatty(STDERR_FILENO) == 1), mLineInterval(lineInterval), mStart(Clock::now()), mLastLine(mStart)
{
}

ProgressBar::~ProgressBar()
{
    if (mTerminal && mShown.load() >= 0) std::fputs("\r\033[K", stderr);
}

void
ProgressBar::update(double fraction)
{
    const int percent = int(fraction * 100.0);
    int shown = mShown.load();
    if (percent <= shown) return;
    if (mTerminal) {
        if (!mShown.compare_exchange_strong(shown, percent)) return;
        std::lock_guard<std::mutex> lock(mMutex);
        const int filled = percent * kBarWidth / 100;
        std::fprintf(stderr, "\rrendering [%s%s] %3d%%", std::string(filled, '#').c_str(),
                     std::string(kBarWidth - filled, '.').c_str(), percent);
        std::fflush(stderr);
        return;
    }
    // Off a terminal: a whole line now and then, so a long render is seen to move.
    std::lock_guard<std::mutex> lock(mMutex);
    const Clock::time_point now = Clock::now();
    if (now - mLastLine < mLineInterval || percent >= 100) return;
    mLastLine = now;
    mShown.store(percent);
    const double seconds = std::chrono::duration<double>(now - mStart).count();
    std::fprintf(stderr, "zeta: rendering %d%% (%.0f s)\n", percent, seconds);
    std::fflush(stderr);
}

} // namespace zeta::cli
