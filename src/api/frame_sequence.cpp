#include "zeta/frame_sequence.h"

#include "api/loaded_render.h"
#include "core/format.h"
#include "core/stopwatch.h"
#include "render/render_budget.h"
#include "render/volume_scene.h"
#include "zeta/camera.h"
#include "zeta/error.h"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <future>
#include <optional>

namespace zeta {

namespace {

/// Widest frame padding accepted, digits.
constexpr int kMaxPadding = 9;

bool
parseInt(std::string_view text, int& value)
{
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end && !text.empty();
}

/// One frame pattern found in a path: [begin, end) and its padding.
struct PatternAt {
    std::size_t begin = std::string::npos, end = 0;
    int padding = 0;
};

/// The first frame pattern at or after @a from.
PatternAt
findPattern(const std::string& p, std::size_t from)
{
    for (std::size_t i = from; i < p.size(); ++i) {
        if (p[i] == '#') {
            std::size_t j = i;
            while (j < p.size() && p[j] == '#') ++j;
            return {i, j, int(j - i)};
        }
        if (p[i] == '%') {
            std::size_t j = i + 1;
            while (j < p.size() && std::isdigit(static_cast<unsigned char>(p[j]))) ++j;
            if (j < p.size() && p[j] == 'd') {
                int padding = 0;
                if (j > i + 1 && !parseInt(std::string_view(p).substr(i + 1, j - i - 1), padding)) padding = 0;
                return {i, j + 1, padding};
            }
        }
        if (p[i] == '$' && i + 1 < p.size() && p[i + 1] == 'F') {
            std::size_t j = i + 2;
            while (j < p.size() && std::isdigit(static_cast<unsigned char>(p[j]))) ++j;
            int padding = 0;
            if (j > i + 2 && !parseInt(std::string_view(p).substr(i + 2, j - i - 2), padding)) padding = 0;
            return {i, j, padding};
        }
    }
    return {};
}

std::string
padded(int frame, int padding)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%0*d", padding, frame);
    return buffer;
}

bool
exists(const std::string& path)
{
    std::error_code ec;
    return std::filesystem::exists(path, ec);
}

/// The job of frame @a frame: its input and outputs substituted.
RenderJob
jobOfFrame(const RenderJob& job, int frame)
{
    RenderJob j = job;
    j.scene.volume.file = framePath(job.scene.volume.file, frame);
    for (Output& out : j.scene.outputs) out.path = framePath(out.path, frame);
    return j;
}

} // namespace

FrameRange
FrameRange::parse(const std::string& text)
{
    auto fail = [&] {
        throw InputError("--frames " + text + ": must be FIRST-LAST[:STEP] with FIRST <= LAST and STEP >= 1, or N");
    };
    FrameRange r;
    std::string_view t(text);
    const std::size_t colon = t.find(':');
    if (colon != std::string_view::npos) {
        if (!parseInt(t.substr(colon + 1), r.step) || r.step < 1) fail();
        t = t.substr(0, colon);
    }
    // The dash between the two frames: not one that is the first frame's sign.
    const std::size_t dash = t.find('-', 1);
    if (dash == std::string_view::npos) {
        if (colon != std::string_view::npos || !parseInt(t, r.first)) fail();
        r.last = r.first;
        return r;
    }
    if (!parseInt(t.substr(0, dash), r.first) || !parseInt(t.substr(dash + 1), r.last) || r.first > r.last) fail();
    return r;
}

std::vector<int>
FrameRange::frames() const
{
    std::vector<int> f;
    for (long long k = first; k <= last; k += step) f.push_back(int(k));
    return f;
}

bool
hasFramePattern(const std::string& path)
{
    return findPattern(path, 0).begin != std::string::npos;
}

std::string
framePath(const std::string& pattern, int frame)
{
    std::string out;
    std::size_t from = 0;
    for (PatternAt at = findPattern(pattern, 0); at.begin != std::string::npos; at = findPattern(pattern, from)) {
        if (at.padding > kMaxPadding) {
            throw InputError(pattern + ": a frame pattern pads to at most " + str(kMaxPadding) + " digits");
        }
        out += pattern.substr(from, at.begin - from);
        out += padded(frame, at.padding);
        from = at.end;
    }
    return out + pattern.substr(from);
}

void
renderSequence(const RenderJob& job, const SequenceOptions& options,
               const std::function<void(const FrameReport&)>& onFrame, const RenderControl& control)
{
    if (!hasFramePattern(job.scene.volume.file)) {
        throw InputError(job.scene.volume.file + ": --frames needs a frame pattern in the input (####, %04d or $F4)");
    }
    if (job.scene.outputs.empty()) throw InputError("-o: no output given");
    for (const Output& out : job.scene.outputs) {
        if (!hasFramePattern(out.path)) {
            throw InputError("-o " + out.path + ": a sequence needs a frame pattern in every output (####, %04d or $F4)");
        }
    }
    const std::vector<int> frames = options.range.frames();
    if (!options.skipMissing) {
        for (int f : frames) {
            const std::string input = framePath(job.scene.volume.file, f);
            if (!exists(input)) {
                throw InputError(input + ": frame " + str(f) + " of the sequence is missing (--missing skip renders "
                                 "the others)");
            }
        }
    }

    // A framed camera, fixed on one frame for the whole range.
    RenderJob held = job;
    CameraSettings& camera = held.scene.settings.camera;
    std::optional<VolumeScene> framed;  ///< the framing frame's volume, kept for its render
    std::size_t framedIndex = frames.size();
    if (job.model == Model::Zeta && (!camera.eye || !camera.lookat)) {
        const std::vector<int> anchors = options.framingFrame ? std::vector<int>{*options.framingFrame} : frames;
        for (std::size_t a = 0; a < anchors.size(); ++a) {
            const int f = anchors[a];
            const RenderJob first = jobOfFrame(job, f);
            if (!exists(first.scene.volume.file) && options.skipMissing && !options.framingFrame) continue;
            const VolumeScene& volume = framed.emplace(VolumeScene::load(first.scene));
            if (!options.framingFrame) framedIndex = a;
            const RenderSettings& s = first.scene.settings;
            const Camera c = Camera::resolve(s.camera, worldBoxOf(volume.valueVoxels(), volume.density.grid().transform()),
                                             s.width, s.height);
            camera.eye = c.eye();
            camera.lookat = c.lookat();
            break;
        }
    }

    // Which frames render: not skipped as written already, their input there.
    auto jobOf = [&](std::size_t k) { return jobOfFrame(held, frames[k]); };
    auto written = [&](const RenderJob& j) {
        bool done = options.skipExisting;
        for (const Output& out : j.scene.outputs) done = done && exists(out.path);
        return done;
    };
    auto renders = [&](const RenderJob& j) { return !written(j) && exists(j.scene.volume.file); };

    // The next frame's volume is read while this one renders (zeta's model), if four volumes
    // of this one's size fit in the machine's memory: the read takes a core the render
    // barely uses (the reader is one thread) and hides behind it.
    std::future<VolumeScene> next;
    std::size_t nextIndex = frames.size();
    auto readAhead = [&](std::size_t k, const VolumeScene& current) {
        std::size_t n = k + 1;
        while (n < frames.size() && !renders(jobOf(n))) ++n;
        const std::uint64_t bytes = current.density.grid().memUsage() + (current.field ? current.field->grid().memUsage() : 0);
        if (n == frames.size() || 4 * bytes > machineMemoryBytes()) return;
        nextIndex = n;
        next = std::async(std::launch::async, [j = jobOf(n)] { return loadJobVolume(j); });
    };

    for (std::size_t k = 0; k < frames.size(); ++k) {
        control.check();
        if (framedIndex < k) framed.reset();  // its frame did not render (written already)
        const RenderJob frameJob = jobOf(k);
        FrameReport report;
        report.frame = frames[k];
        report.index = int(k);
        report.count = int(frames.size());
        report.input = frameJob.scene.volume.file;
        for (const Output& out : frameJob.scene.outputs) report.outputs.push_back(out.path);

        if (written(frameJob)) {
            report.status = FrameReport::Status::SkippedExisting;
        } else if (!exists(report.input)) {
            if (!options.skipMissing) {
                throw InputError(report.input + ": frame " + str(frames[k]) +
                                 " of the sequence is missing (--missing skip renders the others)");
            }
            report.status = FrameReport::Status::SkippedMissing;
        } else {
            checkOutputs(frameJob.scene.outputs, {report.input});
            std::optional<RenderOutput> output;
            if (frameJob.model == Model::Zeta) {
                // The frame's time: its wait for the volume (or its read), then its render.
                const auto t0 = Clock::now();
                const VolumeScene volume = nextIndex == k    ? next.get()
                                           : framedIndex == k ? std::move(*framed)
                                                              : loadJobVolume(frameJob);
                framedIndex = frames.size();
                nextIndex = frames.size();
                readAhead(k, volume);
                output.emplace(renderLoaded(volume, frameJob, control));
                output->seconds = secondsSince(t0);
            } else {
                output.emplace(render(frameJob, control));
            }
            writeOutputs(*output, frameJob.scene.outputs);
            report.output = &*output;
            if (onFrame) onFrame(report);
            continue;
        }
        if (onFrame) onFrame(report);
    }
}

} // namespace zeta
