#pragma once
/// @file stats_report.h
/// @brief What --stats prints after a render: the rays, samples, phases and side memory.

#include "zeta/zeta.h"

namespace zeta::cli {

/// Prints the statistics of @a r on stdout, one quantity a line.
void printStats(const RenderOutput& r);

} // namespace zeta::cli
