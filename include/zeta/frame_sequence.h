#pragma once
/// @file frame_sequence.h
/// @brief Frame sequences: paths with a frame pattern (`####`, `%04d`, `$F4`), frame ranges,
/// and rendering a range frame by frame, resumable.

#include "zeta/render_job.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace zeta {

/// @brief The frames of `--frames FIRST-LAST[:STEP]` (or one frame N), in order.
struct FrameRange {
    int first = 1, last = 1, step = 1;

    /// @throw InputError naming --frames for anything but FIRST-LAST[:STEP] with
    /// FIRST <= LAST and STEP >= 1, or one integer (negative frames are written -N).
    static FrameRange parse(const std::string& text);
    std::vector<int> frames() const;
};

/// @brief Whether @a path holds a frame pattern: a run of '#' (its length is the padding),
/// printf's `%d` or `%0Nd`, or Houdini's `$F` or `$FN`.
bool hasFramePattern(const std::string& path);

/// @brief @a pattern with every frame pattern replaced by @a frame, zero-padded to the
/// pattern's width (`####` and `%04d` and `$F4` give 0012 for 12; a sign takes one digit).
std::string framePath(const std::string& pattern, int frame);

/// @brief How renderSequence() treats frames.
struct SequenceOptions {
    FrameRange range;
    bool skipExisting = false;  ///< a frame whose every output exists is not rendered again
    bool skipMissing = false;   ///< a frame whose input is missing is reported, not an error
    /// The frame whose volume frames an automatic camera; unset: the range's first (present)
    /// frame. Farm jobs that each render part of a range name the range's first frame here,
    /// so every job holds the camera one job for the whole range would.
    std::optional<int> framingFrame;
};

/// @brief What became of one frame of a sequence.
struct FrameReport {
    enum class Status { Rendered, SkippedExisting, SkippedMissing };
    int frame = 0;
    int index = 0, count = 0;        ///< its place in the range (0-based) and the range's size
    Status status = Status::Rendered;
    std::string input;               ///< the frame's input file
    std::vector<std::string> outputs;
    const RenderOutput* output = nullptr;  ///< Rendered only; valid during the callback
};

/// @brief Render @a job's frames: job.scene.volume.file and every output path are frame
/// patterns, replaced per frame; each frame's outputs are written (atomically) before the
/// next frame starts, so a sequence stopped at any point resumes with skipExisting.
/// @details Zeta model: a camera framed automatically is framed once, on
/// options.framingFrame or the range's first frame (its first present one with skipMissing),
/// and held for every frame, so frames line up and a resumed sequence renders what an
/// uninterrupted one would. Without skipMissing every input is checked before any frame
/// renders. Worker threads are
/// TBB's, kept between frames. @a onFrame is called on the calling thread after each frame.
/// @throw InputError naming the first missing frame (unless skipMissing) or any bad input;
///        RenderCancelled when cancelled (frames already written stay).
void renderSequence(const RenderJob& job, const SequenceOptions& options,
                    const std::function<void(const FrameReport&)>& onFrame, const RenderControl& control = {});

} // namespace zeta
