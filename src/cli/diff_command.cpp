#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "zeta/deep_image.h"
#include "zeta/error.h"
#include "zeta/image_difference.h"
#include "zeta/image_io.h"

#include <iostream>
#include <memory>

namespace zeta::cli {

namespace {

struct DiffArgs {
    std::string a, b, tolerance;
};

/// Exit code of `zeta diff` when the images differ by more than --tolerance.
constexpr int kDifferExitCode = 1;

/// The image at @a path: a deep one described on stdout and flattened by OpenEXR's rules.
Image
comparable(const std::string& path)
{
    if (!isDeepExr(path)) return readExr(path);
    const DeepImage deep = readDeepExr(path);
    const DeepSummary s = summarizeDeep(deep);
    const PixelRect& w = deep.window;
    std::cout << path << ": deep " << deep.displayWidth << "x" << deep.displayHeight;
    if (!(w == PixelRect{0, 0, deep.displayWidth, deep.displayHeight})) {
        std::cout << " (pixels " << w.x0 << "," << w.y0 << " to " << w.x1 << "," << w.y1 << ")";
    }
    std::cout << ", " << s.samples << " samples in " << s.pixelsWithSamples << " of " << s.pixels << " pixels (at most "
              << s.mostSamples << ", " << (s.pixelsWithSamples ? double(s.samples) / double(s.pixelsWithSamples) : 0.0)
              << " on average)";
    if (s.samples > 0) std::cout << ", Z " << s.zMin << " to " << s.zMax;
    std::cout << ", layers";
    if (deep.layers.empty()) std::cout << " none";
    for (const std::string& l : deep.layers) std::cout << " " << l;
    std::cout << "; compared flattened\n";
    return flattenDeepImage(deep);
}

} // namespace

std::function<void()>
addDiffCommand(CLI::App& app, int& exitCode)
{
    auto args = std::make_shared<DiffArgs>();
    CLI::App* cmd = app.add_subcommand("diff", "Compare two EXR images channel by channel (max |diff|, RMS); a deep one is described and "
                                       "compared flattened");
    cmd->add_option("a", args->a, "First .exr")->required();
    cmd->add_option("b", args->b, "Second .exr")->required();
    cmd->add_option("--tolerance", args->tolerance, "Exit 1 if any channel of any pixel differs by more than this");
    return [args, &exitCode] {
        const double tolerance = args->tolerance.empty() ? -1.0 : parseNumber("--tolerance", args->tolerance);
        if (!args->tolerance.empty() && tolerance < 0.0) throw InputError("--tolerance " + args->tolerance + ": must be >= 0");
        std::cout.precision(4);
        const Image a = comparable(args->a), b = comparable(args->b);
        const ImageDifference d = compareImages(a, b);
        if (!d.sameSize) {
            throw InputError(args->a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + ", " +
                             args->b + " is " + std::to_string(b.width) + "x" + std::to_string(b.height));
        }
        std::cout.precision(3);
        std::cout << "max |diff|  R " << d.maxAbsPerChannel[0] << "  G " << d.maxAbsPerChannel[1] << "  B "
                  << d.maxAbsPerChannel[2] << "  A " << d.maxAbsPerChannel[3] << "\n"
                  << "worst       pixel (" << d.worstX << "," << d.worstY << ") channel " << "RGBA"[d.worstChannel]
                  << "\n"
                  << "rms         " << d.rms << "\n";
        if (tolerance >= 0.0) {
            const bool within = d.maxAbs <= tolerance;
            std::cout << (within ? "within" : "exceeds") << " tolerance " << tolerance << "\n";
            if (!within) exitCode = kDifferExitCode;
        }
    };
}

} // namespace zeta::cli
