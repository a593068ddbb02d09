#pragma once
/// @file span.h
/// @brief An interval of ray time.

namespace zeta {

/// [t0, t1) in ray time: world distance from the ray's entry point into the volume.
struct Span {
    double t0, t1;
};

} // namespace zeta
