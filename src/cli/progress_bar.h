#pragma once
/// @file progress_bar.h
/// @brief A progress bar on stderr, drawn only when stderr is a terminal.

#include <atomic>
#include <mutex>

namespace zeta::cli {

class ProgressBar {
public:
    ProgressBar();
    ~ProgressBar();
    /// Thread-safe; redraws at most once per percent.
    void update(double fraction);
    bool enabled() const { return mEnabled; }

private:
    bool mEnabled;
    std::atomic<int> mShown{-1};
    std::mutex mMutex;
};

} // namespace zeta::cli
