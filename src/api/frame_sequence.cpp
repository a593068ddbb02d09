#include "zeta/frame_sequence.h"

#include "core/format.h"
#include "render/volume_scene.h"
#include "zeta/camera.h"
#include "zeta/error.h"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>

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
    if (job.model == Model::Zeta && (!camera.eye || !camera.lookat)) {
        const std::vector<int> anchors = options.framingFrame ? std::vector<int>{*options.framingFrame} : frames;
        for (int f : anchors) {
            const RenderJob first = jobOfFrame(job, f);
            if (!exists(first.scene.volume.file) && options.skipMissing && !options.framingFrame) continue;
            const VolumeScene volume = VolumeScene::load(first.scene);
            const RenderSettings& s = first.scene.settings;
            const Camera c = Camera::resolve(s.camera, worldBoxOf(volume.valueVoxels(), volume.density.grid().transform()),
                                             s.width, s.height);
            camera.eye = c.eye();
            camera.lookat = c.lookat();
            break;
        }
    }

    for (std::size_t k = 0; k < frames.size(); ++k) {
        control.check();
        const RenderJob frameJob = jobOfFrame(held, frames[k]);
        FrameReport report;
        report.frame = frames[k];
        report.index = int(k);
        report.count = int(frames.size());
        report.input = frameJob.scene.volume.file;
        for (const Output& out : frameJob.scene.outputs) report.outputs.push_back(out.path);

        bool done = options.skipExisting;
        for (const std::string& path : report.outputs) done = done && exists(path);
        if (done) {
            report.status = FrameReport::Status::SkippedExisting;
        } else if (!exists(report.input)) {
            if (!options.skipMissing) {
                throw InputError(report.input + ": frame " + str(frames[k]) +
                                 " of the sequence is missing (--missing skip renders the others)");
            }
            report.status = FrameReport::Status::SkippedMissing;
        } else {
            checkOutputs(frameJob.scene.outputs, {report.input});
            const RenderOutput output = render(frameJob, control);
            writeOutputs(output, frameJob.scene.outputs);
            report.output = &output;
            if (onFrame) onFrame(report);
            continue;
        }
        if (onFrame) onFrame(report);
    }
}

} // namespace zeta
