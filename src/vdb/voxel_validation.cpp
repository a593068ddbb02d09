#include "vdb/voxel_validation.h"

#include <openvdb/tools/ChangeBackground.h>

#include <cmath>
#include <sstream>

namespace zeta {

namespace {

/// How many bad voxel positions a message quotes.
constexpr std::size_t kMaxExamples = 3;

enum class Badness { None, NaN, Infinite, Negative };

Badness
classify(float v)
{
    if (std::isnan(v)) return Badness::NaN;
    if (std::isinf(v)) return Badness::Infinite;
    if (v < 0.0f) return Badness::Negative;
    return Badness::None;
}

void
count(BadVoxelReport& report, Badness b, std::uint64_t voxels, const openvdb::Coord& where)
{
    switch (b) {
    case Badness::NaN: report.nan += voxels; break;
    case Badness::Infinite: report.infinite += voxels; break;
    case Badness::Negative: report.negative += voxels; break;
    case Badness::None: return;
    }
    if (report.examples.size() < kMaxExamples) report.examples.push_back(where);
}

} // namespace

std::string
BadVoxelReport::describe() const
{
    std::ostringstream os;
    const char* sep = "";
    if (nan) { os << sep << nan << " NaN"; sep = ", "; }
    if (infinite) { os << sep << infinite << " infinite"; sep = ", "; }
    if (negative) { os << sep << negative << " negative"; sep = ", "; }
    os << (total() == 1 ? " voxel" : " voxels");
    if (!examples.empty()) {
        os << ", e.g. at index";
        for (const auto& c : examples) os << " [" << c.x() << "," << c.y() << "," << c.z() << "]";
    }
    if (badBackground) os << " (and a bad background value)";
    return os.str();
}

BadVoxelReport
validateVoxels(openvdb::FloatGrid& grid, BadVoxelPolicy policy)
{
    BadVoxelReport report;
    const bool sanitize = policy == BadVoxelPolicy::Sanitize;

    // Every stored value: leaf voxels (active or not) and tiles at every level. Inactive
    // tiles holding the background are the background itself, reported once below, not
    // as the billions of voxels the internal nodes' empty tiles span.
    const float background = grid.background();
    const Badness backgroundBadness = classify(background);
    for (auto iter = grid.tree().beginValueAll(); iter; ++iter) {
        const Badness b = classify(*iter);
        if (b == Badness::None) continue;
        const bool isBackground = !iter.isValueOn() && iter.isTileValue() && b == backgroundBadness &&
                                  (std::isnan(*iter) || *iter == background);
        if (!isBackground) count(report, b, iter.getVoxelCount(), iter.getCoord());
        if (sanitize) iter.setValue(0.0f);
    }

    // The background fills all space outside the tree's nodes.
    if (backgroundBadness != Badness::None) {
        report.badBackground = true;
        if (sanitize) openvdb::tools::changeBackground(grid.tree(), 0.0f);
    }
    return report;
}

} // namespace zeta
