/// @file settings_validation.cpp
/// @brief validate(RenderSettings) of zeta/settings.h: every setting of a zeta-model render
/// checked against its range, each message naming the option as the CLI spells it.

#include "core/format.h"
#include "core/vector_checks.h"
#include "simd/simd_level.h"
#include "zeta/error.h"
#include "zeta/image_parts.h"
#include "zeta/limits.h"
#include "zeta/options.h"
#include "zeta/settings.h"

#include <cmath>
#include <string>

namespace zeta {

void
validate(const RenderSettings& s)
{
    auto fail = [](const std::string& what) { throw InputError(what); };
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide) {
        fail("--res " + str(s.width) + "x" + str(s.height) + ": each side must be 1 to " + str(kMaxImageSide));
    }
    if (s.crop) checkCrop(*s.crop, s.width, s.height);
    if (!(s.stepVoxels > 0.0) || !std::isfinite(s.stepVoxels)) fail("--step " + str(s.stepVoxels) + ": must be > 0");
    if (!(s.shadowStepVoxels > 0.0) || !std::isfinite(s.shadowStepVoxels)) {
        fail("--shadow-step " + str(s.shadowStepVoxels) + ": must be > 0");
    }
    if (!isFinite(s.background)) fail("--background " + str(s.background) + ": must be finite");
    if (!(s.minTransmittance >= 0.0 && s.minTransmittance < 1.0)) {
        fail("--min-transmittance " + str(s.minTransmittance) + ": must be in [0, 1)");
    }
    if (s.tableSize < 1 || s.tableSize > kMaxTableSize) {
        fail("--table-size " + str(s.tableSize) + ": must be 1 to " + str(kMaxTableSize));
    }
    if (!(s.offset >= 0.0 && s.offset < 1.0)) fail("--offset " + str(s.offset) + ": must be in [0, 1)");
    if (s.quadrature == Quadrature::Exact && s.sampler != SamplerKind::Nearest) {
        fail("--quadrature exact integrates piecewise-constant voxels: it needs --sampler nearest");
    }
    resolveSimd(s.simd);  // names --simd where this CPU lacks what it asks for
    if (s.threads < 0 || s.threads > kMaxThreads) {
        fail("--threads " + str(s.threads) + ": must be 0 (all cores) to " + str(kMaxThreads));
    }
    if (s.deepSamples < 1 || s.deepSamples > kMaxDeepSamples) {
        fail("--deep-samples " + str(s.deepSamples) + ": must be 1 to " + str(kMaxDeepSamples));
    }
    const MotionBlur& m = s.motion;
    if (!(std::isfinite(m.open) && std::isfinite(m.close) && m.open <= m.close)) {
        fail("--shutter " + str(m.open) + "," + str(m.close) + ": must be OPEN,CLOSE with OPEN <= CLOSE (frames)");
    }
    if (!(m.fps > 0.0 && std::isfinite(m.fps))) fail("--fps " + str(m.fps) + ": must be > 0");
    if (m.samples < 1 || m.samples > kMaxMotionSamples) {
        fail("--motion-samples " + str(m.samples) + ": must be 1 to " + str(kMaxMotionSamples));
    }
    const PathTracing& p = s.path;
    if (p.spp < 1 || p.spp > kMaxPathSamples) fail("--spp " + str(p.spp) + ": must be 1 to " + str(kMaxPathSamples));
    if (p.maxBounces < 0 || p.maxBounces > kMaxPathBounces) {
        fail("--max-bounces " + str(p.maxBounces) + ": must be 0 to " + str(kMaxPathBounces));
    }
    if (!(p.tolerance >= 0.0 && std::isfinite(p.tolerance))) {
        fail("--tolerance " + str(p.tolerance) + ": must be > 0");
    }
    for (const auto& a : s.aovs) {
        if (!isAovName(a)) fail("--aov " + a + ": unknown layer (known: " + joinNames(aovNames(), ", ") + ")");
    }
    const CameraSettings& c = s.camera;
    if (c.fovDegrees && !(*c.fovDegrees > 0.0 && *c.fovDegrees < kMaxFovDegrees)) {
        fail("--fov " + str(*c.fovDegrees) + ": must be in (0, 180)");
    }
    if (c.fovDegrees && c.orthoWidth) {
        fail("--fov and --ortho: an orthographic camera has no field of view; give one or the other");
    }
    if (c.orthoWidth && !(*c.orthoWidth > 0.0 && std::isfinite(*c.orthoWidth))) {
        fail("--ortho " + str(*c.orthoWidth) + ": must be > 0");
    }
    if (!(c.clipNear >= 0.0 && std::isfinite(c.clipNear) && c.clipFar > c.clipNear)) {
        fail("--clip " + str(c.clipNear) + "," + str(c.clipFar) + ": must be NEAR,FAR with 0 <= NEAR < FAR");
    }
    if (c.eye && !isFinite(*c.eye)) fail("--eye " + str(*c.eye) + ": must be finite");
    if (c.lookat && !isFinite(*c.lookat)) fail("--lookat " + str(*c.lookat) + ": must be finite");
    if (!isFinite(c.up) || !(c.up.length() > 0.0)) fail("--up " + str(c.up) + ": must be a non-zero vector");
}

} // namespace zeta
