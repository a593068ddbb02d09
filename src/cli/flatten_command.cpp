/// @file flatten_command.cpp
/// @brief `zeta flatten`: a deep EXR composited to a flat image, optionally held out behind a
/// depth, as a compositor would show it.

#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "zeta/deep_image.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/image_io.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace zeta::cli {

namespace {

struct FlattenArgs {
    std::string input, output, holdout;
};

void
flatten(const FlattenArgs& a)
{
    std::optional<double> holdout;
    if (!a.holdout.empty()) {
        holdout = parseNumber("--holdout", a.holdout);
        if (!(*holdout >= 0.0)) throw InputError("--holdout " + a.holdout + ": must be a depth >= 0");
    }
    const bool exr = hasExtension(a.output, ".exr");
    checkOutputs({Output{a.output, {}, {}, false}}, {a.input});
    if (!std::filesystem::is_regular_file(a.input)) throw InputError(a.input + ": no such file");
    if (!isDeepExr(a.input)) throw InputError(a.input + ": is not a deep EXR (zeta render --deep writes one)");
    const Image image = flattenDeepImage(readDeepExr(a.input), holdout);
    if (exr) {
        writeExr(image, a.output);
    } else {
        writePng(image, a.output);
    }
    std::cout << "zeta: flattened " << a.input << (holdout ? " held out behind " + a.holdout : std::string())
              << " into " << a.output << " (" << image.width << "x" << image.height << ")\n";
}

} // namespace

std::function<void()>
addFlattenCommand(CLI::App& app)
{
    auto args = std::make_shared<FlattenArgs>();
    CLI::App* cmd = app.add_subcommand(
        "flatten", "Composite a deep EXR into a flat image (OpenEXR's rules), optionally held out behind a depth");
    cmd->add_option("input", args->input, "The deep .exr")->required();
    cmd->add_option("-o,--output,--out", args->output, "The flat image: .exr (RGBA and the deep layers) or .png")
        ->required();
    cmd->add_option("--holdout", args->holdout,
                    "Hold out everything behind this depth along the view axis (world units), as a card there "
                    "would; the sample it cuts keeps 1 - (1 - A)^f of its opacity")
        ->type_name("Z");
    return [args] { flatten(*args); };
}

} // namespace zeta::cli
