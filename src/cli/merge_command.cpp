#include "cli/commands.h"
#include "core/error.h"
#include "zeta/zeta.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace zeta::cli {

namespace {

struct MergeArgs {
    std::string output;
    std::vector<std::string> parts;
};

} // namespace

std::function<void()>
addMergeCommand(CLI::App& app)
{
    auto args = std::make_shared<MergeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "merge", "Stitch EXR parts (--crop / --tile renders) into the whole image, bit-identical to a full render");
    cmd->add_option("-o,--output", args->output, "The whole image, .exr")->required();
    cmd->add_option("parts", args->parts, "The parts, .exr, covering every pixel once")->required();
    return [args] {
        checkOutputs({Output{args->output, {}}}, args->parts);
        if (std::filesystem::path(args->output).extension() != ".exr") {
            throw InputError("-o " + args->output + ": zeta merge writes an .exr");
        }
        std::vector<Image> parts;
        for (const std::string& path : args->parts) parts.push_back(readExr(path));
        const Image whole = mergeParts(parts, args->parts);
        writeExr(whole, args->output);
        std::cout << "zeta: merged " << parts.size() << " parts into " << args->output << " (" << whole.width << "x"
                  << whole.height << ")\n";
    };
}

} // namespace zeta::cli
