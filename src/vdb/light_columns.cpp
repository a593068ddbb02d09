#include "vdb/light_columns.h"

#include "core/convention.h"
#include "vdb/active_blocks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeta {

namespace {

/// A unit vector perpendicular to unit @a d: across its smallest component, for precision.
openvdb::Vec3d
perpendicular(const openvdb::Vec3d& d)
{
    const openvdb::Vec3d a = std::abs(d.x()) <= std::abs(d.y()) && std::abs(d.x()) <= std::abs(d.z())
                                 ? openvdb::Vec3d(1, 0, 0)
                                 : (std::abs(d.y()) <= std::abs(d.z()) ? openvdb::Vec3d(0, 1, 0) : openvdb::Vec3d(0, 0, 1));
    return d.cross(a).unit();
}

/// The corner @a c (bits x, y, z) of the box [lo, hi].
openvdb::Vec3d
corner(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi, int c)
{
    return openvdb::Vec3d((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
}

/// Every block of @a tree as a continuous index box: a leaf's [o, o + 8], an active tile's box.
template <typename TreeT, typename F>
void
forEachBlockBox(const TreeT& tree, F&& f)
{
    forEachActiveBlock(tree, [&](const openvdb::CoordBBox& b) {
        f(b.min().asVec3d(), b.max().asVec3d() + openvdb::Vec3d(1.0));
    });
}

} // namespace

template <typename TreeT>
LightColumns::LightColumns(const TreeT& tree, const openvdb::Vec3d& dir)
    : mDir(dir.unit()), mU(perpendicular(mDir)), mV(mDir.cross(mU).unit())
{
    // The plane's extent: the projection of every block's corners.
    double u0 = std::numeric_limits<double>::max(), v0 = u0, u1 = std::numeric_limits<double>::lowest(), v1 = u1;
    forEachBlockBox(tree, [&](const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) {
        const Footprint f = footprint(lo, hi);
        u0 = std::min(u0, f.u0);
        u1 = std::max(u1, f.u1);
        v0 = std::min(v0, f.v0);
        v1 = std::max(v1, f.v1);
    });
    if (u0 > u1) return;  // no block at all
    // As wide as the footprints add() enters (each widened by the slack).
    u0 -= kExitSlack;
    v0 -= kExitSlack;
    u1 += kExitSlack;
    v1 += kExitSlack;
    const double nu = std::floor((u1 - u0) * kInvColumnSide) + 1.0, nv = std::floor((v1 - v0) * kInvColumnSide) + 1.0;
    if (nu * nv > double(kMaxColumns)) return;
    mU0 = u0;
    mV0 = v0;
    mNu = int(nu);
    mNv = int(nv);
    mReach.assign(std::size_t(mNu) * std::size_t(mNv), std::numeric_limits<float>::lowest());
    forEachBlockBox(tree, [&](const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) { add(lo, hi); });
}

LightColumns::Footprint
LightColumns::footprint(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) const
{
    Footprint f{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest(),
                std::numeric_limits<double>::lowest()};
    for (int c = 0; c < 8; ++c) {
        const openvdb::Vec3d p = corner(lo, hi, c);
        f.u0 = std::min(f.u0, p.dot(mU));
        f.u1 = std::max(f.u1, p.dot(mU));
        f.v0 = std::min(f.v0, p.dot(mV));
        f.v1 = std::max(f.v1, p.dot(mV));
        f.reach = std::max(f.reach, p.dot(mDir));
    }
    return f;
}

void
LightColumns::add(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi)
{
    Footprint f = footprint(lo, hi);
    // Widened by the slack, so that a ray grazing the block's silhouette finds it in its
    // column whatever the rounding of its (u, v); the reach rounded up to float, so that the
    // table never holds less.
    f.u0 -= kExitSlack;
    f.v0 -= kExitSlack;
    f.u1 += kExitSlack;
    f.v1 += kExitSlack;
    const float stored = std::nextafter(float(f.reach), std::numeric_limits<float>::max());
    const int i0 = std::max(0, floorToInt((f.u0 - mU0) * kInvColumnSide));
    const int i1 = std::min(mNu - 1, floorToInt((f.u1 - mU0) * kInvColumnSide));
    const int j0 = std::max(0, floorToInt((f.v0 - mV0) * kInvColumnSide));
    const int j1 = std::min(mNv - 1, floorToInt((f.v1 - mV0) * kInvColumnSide));
    for (int i = i0; i <= i1; ++i) {
        float* row = mReach.data() + std::size_t(i) * std::size_t(mNv);
        for (int j = j0; j <= j1; ++j) row[j] = std::max(row[j], stored);
    }
}

template LightColumns::LightColumns(const openvdb::FloatTree&, const openvdb::Vec3d&);
template LightColumns::LightColumns(const openvdb::MaskTree&, const openvdb::Vec3d&);

} // namespace zeta
