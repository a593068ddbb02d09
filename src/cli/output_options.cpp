/// @file output_options.cpp
/// @brief The output options of `zeta render` (output_options.h).

#include "cli/output_options.h"

#include "cli/option_parsing.h"
#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/limits.h"

#include <algorithm>

namespace zeta::cli {

namespace {

/// The comma-separated --aov list.
std::vector<std::string>
splitList(const std::string& text)
{
    std::vector<std::string> items;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        const std::size_t end = comma == std::string::npos ? text.size() : comma;
        if (end > start) items.push_back(text.substr(start, end - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return items;
}

} // namespace

void
addOutputOptions(CLI::App* cmd, OutputArgs& args, const RenderSettings& d, const std::string& group)
{
    cmd->add_option("-o,--output,--out", args.output,
                    "Output image: .exr (float RGBA and AOVs) or .png (8-bit sRGB); replaces a scene file's outputs")
        ->type_name("FILE")->group(group);
    cmd->add_option("--png", args.png, "Also write an 8-bit sRGB PNG preview")->type_name("FILE.png")->group(group);
    cmd->add_option("--aov", args.aov,
                    "Layers of the EXR beside RGBA, comma-separated: transmittance, emission, scatter (per light "
                    "too when there are several), depth (half-opacity and mean distance), samples, variance (--integrator path: the squared standard error of RGB)")
        ->type_name("NAME,...")->group(group);
    cmd->add_option("--deep", args.deep,
                    "Also write a deep EXR: per pixel, volumetric samples front to back (R G B A Z ZBack, Z along "
                    "the view axis; --aov emission and scatter as deep layers), for holdouts in compositing")
        ->type_name("FILE.exr")->group(group);
    cmd->add_option("--deep-samples", args.deepSamples,
                    "Most samples of a deep pixel, each about an equal share of its opacity (default " +
                        std::to_string(d.deepSamples) + ")")
        ->type_name("N")->group(group);
    cmd->add_flag("--exr-half", args.exrHalf,
                  "Write the EXR's channels as 16-bit halves (11 significant bits; values past 65504 become inf); "
                  "a deep EXR stays float")
        ->group(group);
    cmd->add_option("--exr-compression", args.exrCompression,
                    "The EXR's compression: " + choiceHelp(ExrCompression::Zip))
        ->type_name(choiceType<ExrCompression>())->group(group);
}

void
applyOutputArgs(const OutputArgs& a, Scene& scene)
{
    RenderSettings& s = scene.settings;
    // -o replaces the scene file's outputs; --aov names the layers of its EXR.
    if (!a.png.empty() && !hasExtension(a.png, ".png")) throw InputError("--png " + a.png + ": must end in .png");
    if (!a.png.empty() && hasExtension(a.output, ".png")) {
        throw InputError("-o " + a.output + " and --png " + a.png + ": give one PNG output");
    }
    if (!a.aov.empty() && a.output.empty() && a.deep.empty()) {
        throw InputError("--aov " + a.aov + ": names the layers of -o's EXR (and --deep's); give -o (a scene file's "
                         "outputs list their own \"aovs\")");
    }
    if (!a.output.empty()) scene.outputs = {Output{a.output, splitList(a.aov), {}, false}};
    if (!a.png.empty()) scene.outputs.push_back(Output{a.png, {}, {}, false});
    if (!a.deep.empty()) {
        if (!hasExtension(a.deep, ".exr")) throw InputError("--deep " + a.deep + ": must end in .exr");
        for (const Output& out : scene.outputs) {
            if (out.path == a.deep) throw InputError("--deep " + a.deep + ": is already an output; give it its own file");
        }
        scene.outputs.push_back(Output{a.deep, splitList(a.aov), {}, true});
    }
    if (scene.outputs.empty()) throw InputError("-o: no output given, and the scene file names none");
    const bool deep = std::any_of(scene.outputs.begin(), scene.outputs.end(), [](const Output& o) { return o.deep; });
    if (!a.deepSamples.empty()) {
        if (!deep) throw InputError("--deep-samples " + a.deepSamples + ": no output is deep; give --deep FILE.exr");
        s.deepSamples = parseInt("--deep-samples", a.deepSamples, 1, kMaxDeepSamples);
    }
    s.aovs.clear();
    for (const Output& out : scene.outputs) {
        for (const std::string& aov : out.aovs) {
            if (std::find(s.aovs.begin(), s.aovs.end(), aov) == s.aovs.end()) s.aovs.push_back(aov);
        }
    }
}

void
applyExrFormat(const OutputArgs& a, std::vector<Output>& outputs)
{
    if (!a.exrHalf && a.exrCompression.empty()) return;
    const bool compressionGiven = !a.exrCompression.empty();
    const ExrCompression compression =
        compressionGiven ? parseChoice<ExrCompression>("--exr-compression", a.exrCompression) : ExrCompression::Zip;
    bool exr = false;
    for (Output& out : outputs) {
        if (!hasExtension(out.path, ".exr")) continue;
        exr = true;
        if (a.exrHalf && !out.deep) out.exr.half = true;  // deep samples stay float
        if (compressionGiven) out.exr.compression = compression;
    }
    if (!exr) {
        throw InputError(std::string(a.exrHalf ? "--exr-half" : "--exr-compression " + a.exrCompression) +
                         ": no output is an .exr (" + outputs.front().path + ")");
    }
}

void
checkPartOutputs(const std::vector<Output>& outputs)
{
    for (const Output& out : outputs) {
        if (!hasExtension(out.path, ".exr")) {
            throw InputError("-o " + out.path + ": a --crop or --tile part must be an .exr (zeta merge stitches them)");
        }
    }
}

} // namespace zeta::cli
