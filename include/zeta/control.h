#pragma once
/// @file control.h
/// @brief What a caller steers a running render with: progress reports and cancellation.

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace zeta {

/// Called from worker threads with the fraction of the render done, in [0, 1]; it must be
/// thread-safe and cheap (it runs once per image tile).
using ProgressCallback = std::function<void(double fraction)>;

/// @brief A flag any thread may raise to stop the renders that watch it.
/// @details Renders check it before every image tile and between setup phases, so one
/// stops within about a tile's work (milliseconds) of cancel().
class CancelToken {
public:
    void cancel() { mCancelled.store(true, std::memory_order_relaxed); }
    bool cancelled() const { return mCancelled.load(std::memory_order_relaxed); }
    /// Lower the flag so the token can watch another render.
    void reset() { mCancelled.store(false, std::memory_order_relaxed); }

private:
    std::atomic<bool> mCancelled{false};
};

/// @brief Thrown by a render whose CancelToken was raised; nothing of it is returned.
class RenderCancelled : public std::runtime_error {
public:
    RenderCancelled() : std::runtime_error("render cancelled") {}
};

/// Called with one line the caller should show before a long wait (zeta's CLI prints it
/// on stderr): a large render's estimate. Called from the calling thread, before the work.
using NoticeCallback = std::function<void(const std::string& line)>;

/// @brief Progress callback, cancellation token and notices of one render call (all optional).
struct RenderControl {
    ProgressCallback progress;
    const CancelToken* cancel = nullptr;
    NoticeCallback notice;

    RenderControl() = default;
    /// Implicit, so a bare progress callback serves as a control.
    RenderControl(ProgressCallback p, const CancelToken* c = nullptr) : progress(std::move(p)), cancel(c) {}

    bool cancelled() const { return cancel && cancel->cancelled(); }
    /// @throw RenderCancelled if the token was raised.
    void check() const
    {
        if (cancelled()) throw RenderCancelled();
    }
    void report(double fraction) const
    {
        if (progress) progress(fraction);
    }
    void note(const std::string& line) const
    {
        if (notice && !line.empty()) notice(line);
    }
};

} // namespace zeta
