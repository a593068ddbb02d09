#include "cli/commands.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/zeta.h"

#include <iostream>
#include <memory>

namespace zeta::cli {

namespace {

struct MergeArgs {
    std::string output, frames;
    std::vector<std::string> parts;
};

/// Merges @a parts into @a output.
void
merge(const std::string& output, const std::vector<std::string>& partPaths)
{
    if (!hasExtension(output, ".exr")) {
        throw InputError("-o " + output + ": zeta merge writes an .exr");
    }
    checkOutputs({Output{output, {}, {}, false}}, partPaths);
    // The whole takes the parts' format and kind (flat or deep), which they must share.
    const ExrFormat format = exrFormatOf(partPaths.front());
    const bool deep = isDeepExr(partPaths.front());
    for (const std::string& path : partPaths) {
        if (isDeepExr(path) != deep) {
            throw InputError(path + ": is " + (deep ? "flat" : "deep") + ", " + partPaths.front() + " is " +
                             (deep ? "deep" : "flat") + ": merge deep parts and flat parts apart");
        }
        if (!(exrFormatOf(path) == format)) {
            throw InputError(path + ": its channels or compression differ from " + partPaths.front() + "'s");
        }
    }
    auto report = [&](int width, int height) {
        std::cout << "zeta: merged " << partPaths.size() << (deep ? " deep" : "") << " parts into " << output << " ("
                  << width << "x" << height << ")\n";
    };
    if (deep) {
        std::vector<DeepImage> parts;
        for (const std::string& path : partPaths) parts.push_back(readDeepExr(path));
        const DeepImage whole = mergeDeepParts(parts, partPaths);
        writeDeepExr(whole, output, format.compression);
        return report(whole.width, whole.height);
    }
    std::vector<Image> parts;
    for (const std::string& path : partPaths) parts.push_back(readExr(path));
    const Image whole = mergeParts(parts, partPaths);
    writeExr(whole, output, 1, format);
    report(whole.width, whole.height);
}

} // namespace

std::function<void()>
addMergeCommand(CLI::App& app)
{
    auto args = std::make_shared<MergeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "merge", "Stitch EXR parts (--crop / --tile renders, flat or deep) into the whole image, bit-identical to a "
                 "full render");
    cmd->add_option("-o,--output,--out", args->output, "The whole image, .exr")->required();
    cmd->add_option("parts", args->parts, "The parts, .exr, covering every pixel once")->required();
    cmd->add_option("--frames", args->frames,
                    "Merge frames FIRST-LAST[:STEP] (or N): the output and every part hold a frame pattern "
                    "(####, %04d or $F4)");
    return [args] {
        if (args->frames.empty()) return merge(args->output, args->parts);
        if (!hasFramePattern(args->output)) {
            throw InputError("-o " + args->output + ": --frames needs a frame pattern (####, %04d or $F4)");
        }
        for (int f : FrameRange::parse(args->frames).frames()) {
            std::vector<std::string> parts;
            for (const std::string& p : args->parts) parts.push_back(framePath(p, f));
            merge(framePath(args->output, f), parts);
        }
    };
}

} // namespace zeta::cli
