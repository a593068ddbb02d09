#pragma once
/// @file span_walker.h
/// @brief Per-thread iterator over the spans of one ray where the volume may be non-background.

#include "core/span.h"
#include "vdb/span_topology.h"

#include <optional>
#include <vector>

namespace zeta {

/// @brief Yields, in order, the spans of an index ray that cross the span topology.
/// @details One per thread: it owns a copy of OpenVDB's intersector, which is not thread-safe.
/// Times are the parameter t of the index-space ray origin + t*dir, where dir is the image
/// of a unit world direction, so t is world distance. Each span is widened by
/// kSpanPaddingVoxels on both ends (see below), then clipped to [0, tMax].
class SpanWalker {
public:
    /// CAVEAT: the DDA's crossing times and our lattice times round differently; a sample
    /// within rounding of a span end could fall on the wrong side. Widening spans by this
    /// much (in voxels along the ray) costs a few extra samples that read the true field,
    /// and can never drop one.
    static constexpr double kSpanPaddingVoxels = 1e-6;

    explicit SpanWalker(const SpanTopology& topology)
        : mShift(spanWalkShift(topology.sampler())), mEmpty(topology.empty()), mBox(topology.bbox()),
          mOccupancy(topology.occupancy())
    {
        if (const SpanTopology::Intersector* intersector = topology.intersector()) mIntersector.emplace(*intersector);
    }

    /// Start walking the ray origin + t*dir (index space) for t in [0, tMax].
    void start(const openvdb::Vec3d& origin, const openvdb::Vec3d& dir, double tMax)
    {
        mTMax = tMax;
        mActive = false;
        if (mEmpty || !(tMax > 0.0)) return;
        mPad = kSpanPaddingVoxels / dir.length();
        // Why +0.0 for zero components: Ray::clip scales by 1/dir, and a -0.0 component
        // (1/dir = -inf) on a face of the mask's box gives 0 * -inf = NaN and then rejects
        // the ray, though a nearest sample on the lower face reads the voxel inside.
        openvdb::Vec3d d = dir;
        for (int a = 0; a < 3; ++a) {
            if (d[a] == 0.0) d[a] = 0.0;
        }
        SpanTopology::Ray ray(origin + openvdb::Vec3d(mShift), d, 0.0, tMax);
        if (!mOccupancy) {
            mActive = mIntersector->setIndexRay(ray);
            return;
        }
        // What setIndexRay does (the clip), then the intersector's spans from the bitmap.
        mNext = 0;
        mHits.clear();
        if (ray.clip(mBox)) mOccupancy->hits(ray, mHits);
        mActive = !mHits.empty();
    }

    /// The next span, or nothing when the ray has no more.
    std::optional<Span> next()
    {
        while (mActive) {
            double t0, t1;
            if (mOccupancy) {
                if (mNext == mHits.size()) {
                    mActive = false;
                    break;
                }
                t0 = mHits[mNext].t0;
                t1 = mHits[mNext++].t1;
            } else if (!mIntersector->march(t0, t1)) {
                mActive = false;
                break;
            }
            const double a = std::max(0.0, t0 - mPad), b = std::min(mTMax, t1 + mPad);
            if (b > a) return Span{a, b};
        }
        return std::nullopt;
    }

private:
    double mShift;
    double mTMax = 0.0, mPad = 0.0;
    bool mActive = false;
    bool mEmpty;
    openvdb::CoordBBox mBox;
    /// Where the topology has no bitmap: a copy of its intersector.
    std::optional<SpanTopology::Intersector> mIntersector;
    /// Where the topology has a bitmap: the ray's spans, found at start, and the next one.
    const LeafOccupancy* mOccupancy;
    std::vector<SpanTopology::Ray::TimeSpan> mHits;
    std::size_t mNext = 0;
};

} // namespace zeta
