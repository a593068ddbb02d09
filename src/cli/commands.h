#pragma once
/// @file commands.h
/// @brief The CLI's subcommands: each registers its options and runs after parsing.

#include <CLI/CLI.hpp>

#include <functional>

namespace zeta::cli {

/// Registers `zeta render` on @a app; the returned action runs it (call only if selected).
std::function<void()> addRenderCommand(CLI::App& app);
/// Registers `zeta info`.
std::function<void()> addInfoCommand(CLI::App& app);

} // namespace zeta::cli
