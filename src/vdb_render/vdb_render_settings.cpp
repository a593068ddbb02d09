/// @file vdb_render_settings.cpp
/// @brief validate(VdbRenderSettings) of zeta/vdb_render.h: vdb_render's options, refused
/// where vdb_render would render NaN, loop forever or silently ignore them.

#include "core/format.h"
#include "core/vector_checks.h"
#include "zeta/error.h"
#include "zeta/image_parts.h"
#include "zeta/limits.h"
#include "zeta/vdb_render.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace zeta {

void
validate(const VdbRenderSettings& s)
{
    auto fail = [](const std::string& what) { throw InputError(what); };
    auto positive = [&](const char* option, double v) {
        if (!(v > 0.0) || !std::isfinite(v)) fail(std::string(option) + " " + str(v) + ": must be > 0");
    };
    if (!isFiniteNonNegative(s.absorb)) fail("--absorb " + str(s.absorb) + ": must be finite and >= 0");
    if (!isFiniteNonNegative(s.scatter)) fail("--scatter " + str(s.scatter) + ": must be finite and >= 0");
    for (int c = 0; c < 3; ++c) {
        // The albedo σs/(σa + σs) is 0/0 there: vdb_render renders NaN.
        if (s.absorb[c] + s.scatter[c] == 0.0) {
            fail("--absorb " + str(s.absorb) + " --scatter " + str(s.scatter) +
                 ": absorb + scatter must be > 0 in every channel");
        }
    }
    if (!isFinite(s.lightDir) || s.lightDir.lengthSqr() == 0.0) {
        fail("--light " + str(s.lightDir) + ": the direction must be a finite non-zero vector");
    }
    if (!isFiniteNonNegative(s.lightColor)) fail("--light colour " + str(s.lightColor) + ": must be finite and >= 0");
    if (!(s.gain >= 0.0) || !std::isfinite(s.gain)) fail("--gain " + str(s.gain) + ": must be finite and >= 0");
    if (!(s.cutoff >= 0.0) || !std::isfinite(s.cutoff)) fail("--cutoff " + str(s.cutoff) + ": must be finite and >= 0");
    positive("--step", s.step);
    positive("--shadowstep", s.shadowStep);
    if (!isFinite(s.translate)) fail("--translate " + str(s.translate) + ": must be finite");
    if (s.rotate && s.lookat) fail("--lookat and --rotate: give one or the other, as in vdb_render");
    if (s.rotate && !isFinite(*s.rotate)) fail("--rotate " + str(*s.rotate) + ": must be finite");
    if (s.lookat && !isFinite(*s.lookat)) fail("--lookat " + str(*s.lookat) + ": must be finite");
    if (!isFinite(s.up) || s.up.lengthSqr() == 0.0) fail("--up " + str(s.up) + ": must be a non-zero vector");
    // vdb_render holds the camera's lengths as float: each must be a positive finite float.
    auto positiveFloat = [&](const char* option, double v) {
        if (!(v > 0.0) || !std::isfinite(float(v)) || !(float(v) > 0.0f)) {
            fail(std::string(option) + " " + str(v) + ": must be > 0 and a finite float (at most " +
                 str(std::numeric_limits<float>::max()) + ")");
        }
    };
    positiveFloat("--focal", s.focal);
    if (s.fov && !(float(*s.fov) > 0.0f && *s.fov < kMaxFovDegrees)) {
        fail("--fov " + str(*s.fov) + ": must be in (0, " + str(kMaxFovDegrees) + ")");
    }
    positiveFloat("--aperture", s.aperture);
    positiveFloat("--frame", s.frame);
    positiveFloat("--near", s.nearPlane);
    positiveFloat("--far", s.farPlane);
    if (!(float(s.farPlane) > float(s.nearPlane))) {
        fail("--far " + str(s.farPlane) + ": must be beyond --near " + str(s.nearPlane));
    }
    if (s.shadowCacheSpacing < 1 || s.shadowCacheSpacing > kMaxShadowCacheSpacing ||
        !std::has_single_bit(unsigned(s.shadowCacheSpacing))) {
        fail("--shadow-cache-spacing " + str(s.shadowCacheSpacing) + ": must be 1, 2, 4 or 8 voxels");
    }
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide) {
        fail("--res " + str(s.width) + "x" + str(s.height) + ": each side must be 1 to " + str(kMaxImageSide));
    }
    if (s.crop) checkCrop(*s.crop, s.width, s.height);
    const std::uint64_t pixels = s.crop ? std::uint64_t(s.crop->width()) * std::uint64_t(s.crop->height())
                                        : std::uint64_t(s.width) * std::uint64_t(s.height);
    if (pixels > kMaxImagePixels) {
        fail("--res " + str(s.width) + "x" + str(s.height) + ": over 32768^2 pixels in one image; render it as "
             "--tile parts and zeta merge them");
    }
    if (s.threads < 0 || s.threads > kMaxThreads) {
        fail("--threads " + str(s.threads) + ": must be 0 (all cores) to " + str(kMaxThreads));
    }
}

} // namespace zeta
