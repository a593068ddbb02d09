/// @file cli_options_fuzzer.cpp
/// @brief libFuzzer: the input as a command line (arguments split at newlines) for
/// `zeta render`, parsed (empty values refused, as main refuses them) and turned into a render
/// job, which is validated but not rendered.
/// CLI11's parse errors and InputErrors are the answers; anything else escaping is a find.

#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "zeta/error.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::vector<std::string> args{"zeta", "render"};
    std::string current;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == '\n') {
            args.push_back(current);
            current.clear();
        } else {
            current += char(data[i]);
        }
    }
    args.push_back(current);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());

    CLI::App app{"zeta"};
    app.require_subcommand(1);
    const auto parsed = zeta::cli::addRenderJobParser(app);
    try {
        app.parse(int(argv.size()), argv.data());
        // What main refuses before any work, as it refuses it.
        if (!zeta::cli::emptyValueError(app).empty()) return 0;
        parsed();
    } catch (const CLI::Error&) {
    } catch (const zeta::InputError&) {
    }
    return 0;
}
