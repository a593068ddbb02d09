#include "vdb/light_columns.h"

#include "core/convention.h"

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
    constexpr double D = double(TreeT::LeafNodeType::DIM);
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        const openvdb::Vec3d o = leaf->origin().asVec3d();
        f(o, o + openvdb::Vec3d(D));
    }
    auto it = tree.cbeginValueOn();
    it.setMaxDepth(TreeT::ValueOnCIter::LEAF_DEPTH - 1);  // tiles only: the leaves are above
    for (; it; ++it) {
        openvdb::CoordBBox tile;
        it.getBoundingBox(tile);
        f(tile.min().asVec3d(), tile.max().asVec3d() + openvdb::Vec3d(1.0));
    }
}

} // namespace

template <typename TreeT>
LightColumns::LightColumns(const TreeT& tree, const openvdb::Vec3d& dir)
    : mDir(dir.unit()), mU(perpendicular(mDir)), mV(mDir.cross(mU).unit())
{
    // The plane's extent: the projection of every block's corners.
    double u0 = std::numeric_limits<double>::max(), v0 = u0, u1 = std::numeric_limits<double>::lowest(), v1 = u1;
    forEachBlockBox(tree, [&](const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) {
        for (int c = 0; c < 8; ++c) {
            const openvdb::Vec3d p = corner(lo, hi, c);
            u0 = std::min(u0, p.dot(mU));
            u1 = std::max(u1, p.dot(mU));
            v0 = std::min(v0, p.dot(mV));
            v1 = std::max(v1, p.dot(mV));
        }
    });
    if (u0 > u1) return;  // no block at all
    const double nu = std::floor((u1 - u0) / kColumnSide) + 1.0, nv = std::floor((v1 - v0) / kColumnSide) + 1.0;
    if (nu * nv > double(kMaxColumns)) return;
    mU0 = u0;
    mV0 = v0;
    mNu = int(nu);
    mNv = int(nv);
    mReach.assign(std::size_t(mNu) * std::size_t(mNv), std::numeric_limits<float>::lowest());
    forEachBlockBox(tree, [&](const openvdb::Vec3d& lo, const openvdb::Vec3d& hi) { add(lo, hi); });
}

void
LightColumns::add(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi)
{
    double u0 = std::numeric_limits<double>::max(), v0 = u0, u1 = std::numeric_limits<double>::lowest(), v1 = u1;
    double reach = std::numeric_limits<double>::lowest();
    for (int c = 0; c < 8; ++c) {
        const openvdb::Vec3d p = corner(lo, hi, c);
        u0 = std::min(u0, p.dot(mU));
        u1 = std::max(u1, p.dot(mU));
        v0 = std::min(v0, p.dot(mV));
        v1 = std::max(v1, p.dot(mV));
        reach = std::max(reach, p.dot(mDir));
    }
    // Widened by the slack, so that a ray grazing the block's silhouette finds it in its
    // column whatever the rounding of its (u, v); the reach rounded up to float, so that the
    // table never holds less.
    u0 -= kExitSlack;
    v0 -= kExitSlack;
    u1 += kExitSlack;
    v1 += kExitSlack;
    const float stored = std::nextafter(float(reach), std::numeric_limits<float>::max());
    const int i0 = std::max(0, floorToInt((u0 - mU0) / kColumnSide)), i1 = std::min(mNu - 1, floorToInt((u1 - mU0) / kColumnSide));
    const int j0 = std::max(0, floorToInt((v0 - mV0) / kColumnSide)), j1 = std::min(mNv - 1, floorToInt((v1 - mV0) / kColumnSide));
    for (int i = i0; i <= i1; ++i) {
        float* row = mReach.data() + std::size_t(i) * std::size_t(mNv);
        for (int j = j0; j <= j1; ++j) row[j] = std::max(row[j], stored);
    }
}

double
LightColumns::exitTime(const openvdb::Vec3d& p) const
{
    const int i = floorToInt((p.dot(mU) - mU0) / kColumnSide), j = floorToInt((p.dot(mV) - mV0) / kColumnSide);
    if (i < 0 || j < 0 || i >= mNu || j >= mNv) return -1.0;  // outside every block's shadow
    const float reach = mReach[std::size_t(i) * std::size_t(mNv) + std::size_t(j)];
    if (reach == std::numeric_limits<float>::lowest()) return -1.0;
    return double(reach) - p.dot(mDir) + kExitSlack;
}

template LightColumns::LightColumns(const openvdb::FloatTree&, const openvdb::Vec3d&);
template LightColumns::LightColumns(const openvdb::MaskTree&, const openvdb::Vec3d&);

} // namespace zeta
