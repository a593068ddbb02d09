/// @file info_command.cpp
/// @brief `zeta info`: the grids of a .vdb file (describeVdbFile()).

#include "cli/commands.h"
#include "zeta/vdb_file.h"

#include <iostream>
#include <memory>

namespace zeta::cli {

std::function<void()>
addInfoCommand(CLI::App& app)
{
    auto input = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("info", "List the grids of a .vdb file");
    cmd->add_option("input", *input, "Input .vdb file")->required();
    return [input] { std::cout << describeVdbFile(*input); };
}

} // namespace zeta::cli
