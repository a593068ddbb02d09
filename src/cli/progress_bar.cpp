#include "cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace zeta::cli {

namespace {
constexpr int kBarWidth = 40;
}

ProgressBar::ProgressBar() : mEnabled(::isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar()
{
    if (mEnabled && mShown.load() >= 0) std::fputs("\r\033[K", stderr);
}

void
ProgressBar::update(double fraction)
{
    if (!mEnabled) return;
    const int percent = int(fraction * 100.0);
    int shown = mShown.load();
    if (percent <= shown || !mShown.compare_exchange_strong(shown, percent)) return;
    std::lock_guard<std::mutex> lock(mMutex);
    const int filled = percent * kBarWidth / 100;
    std::fprintf(stderr, "\rrendering [%s%s] %3d%%", std::string(filled, '#').c_str(),
                 std::string(kBarWidth - filled, '.').c_str(), percent);
    std::fflush(stderr);
}

} // namespace zeta::cli
