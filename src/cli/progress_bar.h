#pragma once
/// @file progress_bar.h
/// @brief Progress on stderr: a bar redrawn in place on a terminal; elsewhere (a log, a
/// farm job's output) a line every few seconds.

#include <atomic>
#include <chrono>
#include <mutex>

namespace zeta::cli {

class ProgressBar {
public:
    /// Off a terminal (a log, a farm's job output) a line is printed at most this often.
    static constexpr std::chrono::milliseconds kLineInterval{5000};

    explicit ProgressBar(std::chrono::milliseconds lineInterval = kLineInterval);
    ~ProgressBar();
    /// Thread-safe; redraws at most once per percent (a line at most every lineInterval off a terminal).
    void update(double fraction);

private:
    using Clock = std::chrono::steady_clock;
    bool mTerminal;
    std::atomic<int> mShown{-1};
    std::mutex mMutex;
    std::chrono::milliseconds mLineInterval;
    Clock::time_point mStart, mLastLine;
};

} // namespace zeta::cli
