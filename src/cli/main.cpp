/// @file main.cpp
/// @brief The zeta command line: parse, run one subcommand, map errors to exit codes.
///
/// Exit codes: 0 success, 2 bad input (one line on stderr, nothing written),
/// 1 anything unexpected (also one line), or images beyond `zeta diff --tolerance`;
/// 130 / 143 for a render stopped by SIGINT / SIGTERM (nothing partial written).

#include "cli/commands.h"
#include "cli/interrupts.h"
#include "cli/parse_errors.h"
#include "zeta/error.h"
#include "zeta/vdb_file.h"
#include "zeta/version.h"

#include <csignal>
#include <iostream>
#include <new>

int
main(int argc, char** argv)
{
    CLI::App app{"zeta: a sparse-volume integrator for OpenVDB fog volumes", "zeta"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("zeta ") + zeta::kVersion);
    const auto render = zeta::cli::addRenderCommand(app);
    const auto info = zeta::cli::addInfoCommand(app);
    const auto study = zeta::cli::addStudyCommand(app);
    const auto cloud = zeta::cli::addCloudCommand(app);
    const auto convert = zeta::cli::addConvertCommand(app);
    const auto merge = zeta::cli::addMergeCommand(app);
    const auto flatten = zeta::cli::addFlattenCommand(app);
    int exitCode = 0;
    const auto diff = zeta::cli::addDiffCommand(app, exitCode);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "zeta: error: " << zeta::cli::explainParseError(app, e, argc, argv) << "\n";
        return 2;
    }
    if (const std::string empty = zeta::cli::emptyValueError(app); !empty.empty()) {
        std::cerr << "zeta: error: " << empty << "\n";
        return 2;
    }

    // A damaged file must not crash zeta: its first read runs in a child of a reader process,
    // forked here while zeta has one thread (see SandboxedReader).
    zeta::setSandboxedReads(true);
    zeta::cli::installInterruptHandlers();
    try {
        if (app.got_subcommand("render")) render();
        else if (app.got_subcommand("info")) info();
        else if (app.got_subcommand("diff")) diff();
        else if (app.got_subcommand("study")) study();
        else if (app.got_subcommand("cloud")) cloud();
        else if (app.got_subcommand("convert")) convert();
        else if (app.got_subcommand("merge")) merge();
        else if (app.got_subcommand("flatten")) flatten();
        return exitCode;
    } catch (const zeta::InputError& e) {
        std::cerr << "zeta: error: " << e.what() << "\n";
        return 2;
    } catch (const zeta::RenderCancelled&) {
        const int signal = zeta::cli::interruptSignal();
        std::cerr << "zeta: stopped by " << (signal == SIGTERM ? "SIGTERM" : "SIGINT")
                  << ": the unfinished image was not written (finished frames of a sequence stay)\n";
        return zeta::cli::exitCodeOfSignal(signal ? signal : SIGINT);
    } catch (const std::bad_alloc&) {
        std::cerr << "zeta: error: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "zeta: internal error: " << e.what() << "\n";
        return 1;
    }
}
