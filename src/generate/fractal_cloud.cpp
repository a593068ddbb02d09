#include "zeta/fractal_cloud.h"

#include "core/format.h"
#include "core/parallel_for.h"
#include "zeta/error.h"

#include <openvdb/tools/Prune.h>

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace zeta {

namespace {

using LeafT = openvdb::FloatTree::LeafNodeType;

/// Each octave doubles the frequency (lacunarity 2) and halves the amplitude (gain 0.5).
constexpr double kLacunarity = 2.0;
constexpr double kGain = 0.5;
/// The highest octave may reach this many cycles per voxel: beyond it the noise aliases and
/// a leaf's 8 voxels would span more lattice cells than LatticeCache holds.
constexpr double kMaxCyclesPerVoxel = 0.5;
/// The generator first proves whole blocks of this many voxels a side empty, then leaves.
constexpr int kBlockDim = 64;
constexpr int kLeafDim = int(LeafT::DIM);
/// Lattice points a cache holds per axis. A leaf at <= 0.5 cycles per voxel spans at most
/// 3.5 cells plus a partial one: 6 points; a block bound needing more uses the amplitude.
constexpr int kCachePointsPerAxis = 8;
/// Room for rounding: a box is proved empty only when its noise bound is below the threshold
/// by this much, far more than the ~1e-15 by which the computed noise can differ from exact.
constexpr double kBoundSlack = 1e-9;

/// @brief The 64-bit finalizer of splitmix64 (Steele, Lea, Flood 2014): a bijection that
/// makes every output bit depend on every input bit.
inline std::uint64_t
mix64(std::uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// Odd multipliers that spread the three lattice coordinates over 64 bits before mixing
/// (from the R3 quasirandom sequence and the golden ratio, as 64-bit fractions).
constexpr std::uint64_t kMulX = 0xd1b54a32d192ed03ULL;
constexpr std::uint64_t kMulY = 0xabc98388fb8fac03ULL;
constexpr std::uint64_t kMulZ = 0x8cb92ba72f3d8dd7ULL;
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

/// A hash's top 53 bits as a double in [0, 1).
inline double
unitInterval(std::uint64_t h)
{
    return double(h >> 11) * 0x1.0p-53;
}

/// @brief The value noise's random value at lattice point (i, j, k) of one octave, in [-1, 1).
inline double
latticeValue(std::uint64_t octaveKey, std::int64_t i, std::int64_t j, std::int64_t k)
{
    const std::uint64_t h = mix64(octaveKey + std::uint64_t(i) * kMulX + std::uint64_t(j) * kMulY +
                                  std::uint64_t(k) * kMulZ);
    return 2.0 * unitInterval(h) - 1.0;
}

/// Quintic fade 6u^5 - 15u^4 + 10u^3 (Perlin 2002): monotone on [0, 1], C2 across cells.
inline double
fade(double u)
{
    return u * u * u * (u * (u * 6.0 - 15.0) + 10.0);
}

/// smoothstep on x clamped to [0, 1]: 0 at and below 0, 1 at and above 1.
inline double
smoothstep(double x)
{
    if (x <= 0.0) return 0.0;
    if (x >= 1.0) return 1.0;
    return x * x * (3.0 - 2.0 * x);
}

/// One octave of the fBm: noise coordinate q = voxel * frequency + offset on each axis.
struct Octave {
    double frequency = 0.0;  ///< lattice cells per voxel
    double amplitude = 0.0;  ///< weight in the normalised sum (all weights add up to 1)
    double remaining = 0.0;  ///< sum of the weights of the octaves after this one
    std::uint64_t key = 0;   ///< hash key of its lattice values
    std::array<double, 3> offset{};  ///< lattice shift in cells, so octaves' lattices do not align

    double coordinate(int axis, double voxel) const { return voxel * frequency + offset[axis]; }
};

/// Where a noise coordinate falls: its cell (relative to a cache's first point) and the faded
/// fraction across that cell.
struct AxisSample {
    int cell = 0;
    double s = 0.0;
};

/// @brief The lattice values of one octave over a box of cells, so that voxels sharing cells
/// hash each lattice point once.
class LatticeCache {
public:
    /// Caches points floor(qlo[a]) .. floor(qhi[a]) + 1 on each axis; false if more than
    /// kCachePointsPerAxis would be needed on some axis (nothing is cached then).
    bool fill(const Octave& o, const std::array<double, 3>& qlo, const std::array<double, 3>& qhi)
    {
        for (int a = 0; a < 3; ++a) {
            first_[a] = std::int64_t(std::floor(qlo[a]));
            const std::int64_t n = std::int64_t(std::floor(qhi[a])) + 2 - first_[a];
            if (n > kCachePointsPerAxis) return false;
            n_[a] = int(n);
        }
        for (int i = 0; i < n_[0]; ++i) {
            for (int j = 0; j < n_[1]; ++j) {
                for (int k = 0; k < n_[2]; ++k) {
                    v_[index(i, j, k)] = latticeValue(o.key, first_[0] + i, first_[1] + j, first_[2] + k);
                }
            }
        }
        return true;
    }

    /// The cell and faded fraction of noise coordinate @a q on @a axis (q within the cache).
    AxisSample sample(int axis, double q) const
    {
        const double cell = std::floor(q);
        return {int(std::int64_t(cell) - first_[axis]), fade(q - cell)};
    }
    /// The lattice plane at integer noise coordinate @a k, as a sample (fraction 0).
    AxisSample plane(int axis, std::int64_t k) const { return {int(k - first_[axis]), 0.0}; }
    std::int64_t first(int axis) const { return first_[axis]; }

    /// Value noise at the point the three samples name: the faded trilinear blend of the 8
    /// lattice values of its cell, blended along x, then y, then z.
    double interpolate(const AxisSample& x, const AxisSample& y, const AxisSample& z) const
    {
        auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
        const double* c = &v_[index(x.cell, y.cell, z.cell)];
        constexpr int dx = kCachePointsPerAxis * kCachePointsPerAxis, dy = kCachePointsPerAxis, dz = 1;
        const double x00 = lerp(c[0], c[dx], x.s), x10 = lerp(c[dy], c[dx + dy], x.s);
        const double x01 = lerp(c[dz], c[dx + dz], x.s), x11 = lerp(c[dy + dz], c[dx + dy + dz], x.s);
        return lerp(lerp(x00, x10, y.s), lerp(x01, x11, y.s), z.s);
    }

private:
    static int index(int i, int j, int k) { return (i * kCachePointsPerAxis + j) * kCachePointsPerAxis + k; }

    std::array<std::int64_t, 3> first_{};
    std::array<int, 3> n_{};
    // Only the points fill() names are written, and only those are read.
    std::array<double, kCachePointsPerAxis * kCachePointsPerAxis * kCachePointsPerAxis> v_;
};

/// @brief The cloud as a function of index space, with the bounds that let the generator skip
/// empty space.
class CloudField {
public:
    explicit CloudField(const FractalCloudSettings& s)
        : s_(s), radius2_(double(s.radius) * double(s.radius)), edge_(s.falloff * double(s.radius))
    {
        double total = 0.0, amplitude = 1.0;
        for (int i = 0; i < s.octaves; ++i, amplitude *= kGain) total += amplitude;
        const std::uint64_t seedKey = mix64(s.seed ^ kGolden);
        amplitude = 1.0;
        double frequency = s.frequency;
        for (int i = 0; i < s.octaves; ++i, amplitude *= kGain, frequency *= kLacunarity) {
            Octave o;
            o.frequency = frequency;
            o.amplitude = amplitude / total;
            o.key = mix64(seedKey + std::uint64_t(i + 1) * kGolden);
            for (int a = 0; a < 3; ++a) o.offset[a] = unitInterval(mix64(o.key + std::uint64_t(a + 1)));
            octaves_.push_back(o);
        }
        double remaining = 0.0;
        for (int i = s.octaves - 1; i >= 0; --i) {
            octaves_[i].remaining = remaining;
            remaining += octaves_[i].amplitude;
        }
    }

    /// True if some voxel centre of @a box could hold a value > 0: the box meets the open
    /// ball and an upper bound of the noise over it exceeds the threshold.
    bool mayBeOccupied(const openvdb::CoordBBox& box) const
    {
        double nearest2 = 0.0;  // squared distance from the centre to the box's nearest voxel
        for (int a = 0; a < 3; ++a) {
            const double d = std::max({0.0, double(box.min()[a]), -double(box.max()[a])});
            nearest2 += d * d;
        }
        if (nearest2 >= radius2_) return false;
        double bound = 0.0;
        for (const Octave& o : octaves_) {
            bound += o.amplitude * maxOverBox(o, box);
            if (bound + o.remaining < s_.threshold - kBoundSlack) return false;
        }
        return true;
    }

    /// @brief Writes the value at every voxel of @a box (at most kLeafDim a side) into @a out,
    /// at leaf offsets ((x - min.x) * 64 + (y - min.y) * 8 + (z - min.z)).
    void evaluate(const openvdb::CoordBBox& box, float* out) const
    {
        const openvdb::Coord lo = box.min(), dim = box.dim();
        std::fill(out, out + LeafT::SIZE, 0.0f);
        // Per octave: its lattice values over the box and each voxel row's cell and fraction.
        const int nOctaves = int(octaves_.size());
        std::vector<LatticeCache> caches(octaves_.size());
        std::vector<std::array<std::array<AxisSample, kLeafDim>, 3>> samples(octaves_.size());
        for (int i = 0; i < nOctaves; ++i) {
            const Octave& o = octaves_[i];
            std::array<double, 3> qlo, qhi;
            for (int a = 0; a < 3; ++a) {
                qlo[a] = o.coordinate(a, lo[a]);
                qhi[a] = o.coordinate(a, lo[a] + dim[a] - 1);
            }
            if (!caches[i].fill(o, qlo, qhi)) {
                // validate() keeps every octave at <= 0.5 cycles per voxel, which fits.
                throw std::logic_error("fractal cloud: an octave spans more lattice cells than a leaf cache holds");
            }
            for (int a = 0; a < 3; ++a) {
                for (int v = 0; v < dim[a]; ++v) samples[i][a][v] = caches[i].sample(a, o.coordinate(a, lo[a] + v));
            }
        }
        const double t = s_.threshold;
        for (int x = 0; x < dim[0]; ++x) {
            const double px = lo[0] + x;
            for (int y = 0; y < dim[1]; ++y) {
                const double py = lo[1] + y;
                for (int z = 0; z < dim[2]; ++z) {
                    const double pz = lo[2] + z;
                    // Integer coordinates: r^2 is exact, so the ball test is too.
                    const double r2 = px * px + py * py + pz * pz;
                    if (r2 >= radius2_) continue;
                    double n = 0.0;
                    bool empty = false;
                    for (int i = 0; i < nOctaves; ++i) {
                        n += octaves_[i].amplitude * caches[i].interpolate(samples[i][0][x], samples[i][1][y],
                                                                            samples[i][2][z]);
                        // Every octave's value noise lies in [-1, 1]: the rest cannot lift n
                        // over the threshold. Only the decision "empty" is taken early.
                        if (n + octaves_[i].remaining < t - kBoundSlack) {
                            empty = true;
                            break;
                        }
                    }
                    if (empty || !(n > t)) continue;
                    const double falloff = smoothstep((double(s_.radius) - std::sqrt(r2)) / edge_);
                    const float value = float(s_.density * smoothstep((n - t) / s_.softness) * falloff);
                    if (value > 0.0f) out[(x * kLeafDim + y) * kLeafDim + z] = value;
                }
            }
        }
    }

private:
    /// @brief An upper bound of one octave's value noise over the voxel centres of @a box.
    /// @details Inside one lattice cell value noise is multilinear in the faded fractions,
    /// and the fade is monotone, so over a box within a cell its maximum is at a corner of
    /// the box. Splitting @a box at the lattice planes it crosses, the maximum over the box is
    /// the largest value at the corners of the pieces: the box's own coordinates and the
    /// crossed planes on each axis. A box spanning too many cells gets the amplitude bound 1.
    double maxOverBox(const Octave& o, const openvdb::CoordBBox& box) const
    {
        std::array<double, 3> qlo, qhi;
        for (int a = 0; a < 3; ++a) {
            qlo[a] = o.coordinate(a, box.min()[a]);
            qhi[a] = o.coordinate(a, box.max()[a]);
        }
        LatticeCache cache;
        if (!cache.fill(o, qlo, qhi)) return 1.0;
        std::array<std::vector<AxisSample>, 3> corners;
        for (int a = 0; a < 3; ++a) {
            corners[a].push_back(cache.sample(a, qlo[a]));
            for (std::int64_t k = cache.first(a) + 1; double(k) < qhi[a]; ++k) {
                if (double(k) > qlo[a]) corners[a].push_back(cache.plane(a, k));
            }
            corners[a].push_back(cache.sample(a, qhi[a]));
        }
        double best = -1.0;
        for (const AxisSample& x : corners[0]) {
            for (const AxisSample& y : corners[1]) {
                for (const AxisSample& z : corners[2]) best = std::max(best, cache.interpolate(x, y, z));
            }
        }
        return best;
    }

    FractalCloudSettings s_;
    double radius2_;  ///< squared radius, voxels^2
    double edge_;     ///< width of the sphere's falloff, voxels
    std::vector<Octave> octaves_;
};

/// The origins of the kBlockDim^3 blocks that tile the sphere's bounding box of voxels.
std::vector<openvdb::Coord>
blockOrigins(int radius)
{
    // Voxels with r < radius have |coordinate| <= radius - 1 on each axis.
    const int lo = int(std::floor(double(-(radius - 1)) / kBlockDim)) * kBlockDim;
    const int hi = radius - 1;
    std::vector<openvdb::Coord> origins;
    for (int x = lo; x <= hi; x += kBlockDim) {
        for (int y = lo; y <= hi; y += kBlockDim) {
            for (int z = lo; z <= hi; z += kBlockDim) origins.emplace_back(x, y, z);
        }
    }
    return origins;
}

/// The leaves of one block that hold a value > 0, filled.
std::vector<std::unique_ptr<LeafT>>
blockLeaves(const CloudField& field, const openvdb::Coord& origin)
{
    std::vector<std::unique_ptr<LeafT>> leaves;
    if (!field.mayBeOccupied(openvdb::CoordBBox::createCube(origin, kBlockDim))) return leaves;
    std::array<float, LeafT::SIZE> values;
    for (int x = 0; x < kBlockDim; x += kLeafDim) {
        for (int y = 0; y < kBlockDim; y += kLeafDim) {
            for (int z = 0; z < kBlockDim; z += kLeafDim) {
                const openvdb::CoordBBox box = openvdb::CoordBBox::createCube(origin.offsetBy(x, y, z), kLeafDim);
                if (!field.mayBeOccupied(box)) continue;
                field.evaluate(box, values.data());
                std::unique_ptr<LeafT> leaf;
                for (openvdb::Index n = 0; n < LeafT::SIZE; ++n) {
                    if (!(values[n] > 0.0f)) continue;
                    if (!leaf) leaf = std::make_unique<LeafT>(box.min(), 0.0f, false);
                    leaf->setValueOn(n, values[n]);
                }
                if (leaf) leaves.push_back(std::move(leaf));
            }
        }
    }
    return leaves;
}

/// The shortest decimal text that reads back as @a v.
std::string
exact(double v)
{
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return std::string(buf.data(), end);
}

} // namespace

void
validate(const FractalCloudSettings& s)
{
    auto fail = [](const std::string& what) { throw InputError(what); };
    if (s.radius < 1 || s.radius > kMaxFractalCloudRadius) {
        fail("--radius " + str(s.radius) + ": must be 1 to " + str(kMaxFractalCloudRadius) + " (voxels)");
    }
    if (!(s.falloff > 0.0 && s.falloff <= 1.0)) fail("--falloff " + str(s.falloff) + ": must be in (0, 1]");
    if (s.octaves < 1 || s.octaves > kMaxFractalCloudOctaves) fail("--octaves " + str(s.octaves) + ": must be 1 to " + str(kMaxFractalCloudOctaves));
    if (!(s.frequency > 0.0 && std::isfinite(s.frequency))) {
        fail("--frequency " + str(s.frequency) + ": must be > 0 (cycles per voxel)");
    }
    const double highest = s.frequency * std::pow(kLacunarity, s.octaves - 1);
    if (!(highest <= kMaxCyclesPerVoxel)) {
        fail("--octaves " + str(s.octaves) + " with --frequency " + str(s.frequency) + ": the highest octave has " +
             str(highest) + " cycles per voxel, more than " + str(kMaxCyclesPerVoxel) +
             " (use fewer octaves or a lower frequency)");
    }
    if (!(s.threshold >= -1.0 && s.threshold < 1.0)) fail("--threshold " + str(s.threshold) + ": must be in [-1, 1)");
    if (!(s.softness > 0.0 && s.softness <= 2.0)) fail("--softness " + str(s.softness) + ": must be in (0, 2]");
    if (!(s.density > 0.0 && std::isfinite(s.density))) fail("--density " + str(s.density) + ": must be > 0");
    if (!(s.voxelSize > 0.0 && std::isfinite(s.voxelSize))) fail("--voxel-size " + str(s.voxelSize) + ": must be > 0");
    if (!(std::isfinite(s.drift[0]) && std::isfinite(s.drift[1]) && std::isfinite(s.drift[2]))) {
        fail("--drift " + str(s.drift) + ": must be finite");
    }
    if (!std::isfinite(s.swirl)) fail("--swirl " + str(s.swirl) + ": must be finite");
}

std::string
describe(const FractalCloudSettings& s)
{
    return "radius=" + std::to_string(s.radius) + " falloff=" + exact(s.falloff) + " octaves=" + std::to_string(s.octaves) +
           " frequency=" + exact(s.frequency) + " threshold=" + exact(s.threshold) + " softness=" + exact(s.softness) +
           " density=" + exact(s.density) + " seed=" + std::to_string(s.seed) + " voxel_size=" + exact(s.voxelSize);
}

float
fractalCloudValue(const FractalCloudSettings& s, const openvdb::Coord& ijk)
{
    validate(s);
    std::array<float, LeafT::SIZE> value;
    CloudField(s).evaluate(openvdb::CoordBBox(ijk, ijk), value.data());
    return value[0];
}

openvdb::FloatGrid::Ptr
makeFractalCloud(const FractalCloudSettings& s)
{
    validate(s);
    const CloudField field(s);
    const std::vector<openvdb::Coord> origins = blockOrigins(s.radius);
    std::vector<std::vector<std::unique_ptr<LeafT>>> leaves(origins.size());
    // Grain 1: a block is thousands of voxel evaluations or none, so let TBB balance them.
    parallelFor(tbb::blocked_range<std::size_t>(0, origins.size(), 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b) leaves[b] = blockLeaves(field, origins[b]);
    });

    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(s.voxelSize));
    grid->insertMeta("zeta:generator", openvdb::StringMetadata("fractal_cloud " + describe(s)));
    openvdb::FloatTree& tree = grid->tree();
    // Serial and in block order, though the tree does not depend on the order: leaves are
    // disjoint, each placed by its own origin.
    for (auto& block : leaves) {
        for (auto& leaf : block) tree.addLeaf(leaf.release());
        block.clear();
        block.shrink_to_fit();
    }
    openvdb::tools::prune(tree);
    return grid;
}

} // namespace zeta
