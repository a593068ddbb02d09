#include "zeta/transfer_function.h"

#include "zeta/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace zeta {

namespace {

/// ParaView writes both point lists flat, four numbers a point: [x, r, g, b, ...] and
/// [x, opacity, midpoint, sharpness, ...].
constexpr std::size_t kNumbersPerPoint = 4;

/// The sRGB EOTF (IEC 61966-2-1): below this encoded value the curve is the linear segment.
constexpr double kSrgbLinearLimit = 0.04045;
constexpr double kSrgbLinearSlope = 12.92;
constexpr double kSrgbOffset = 0.055;
constexpr double kSrgbGamma = 2.4;

/// The shortest text that reads back as @a v (0.1 prints as 0.1, not 0.10000000000000001),
/// so that a message shows the numbers as the file has them.
std::string
shortestText(double v)
{
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    return std::string(buf, end);
}

/// Piecewise linear through @a points (x strictly increasing), constant beyond the ends.
template <typename Value>
Value
interpolate(const std::vector<std::pair<double, Value>>& points, double v)
{
    // Only an unvalidated function can be empty; it has nothing to say but 0.
    if (points.empty()) return Value(0.0);
    // A NaN compares false with everything, so it takes the first value, as values below do.
    if (!(v > points.front().first)) return points.front().second;
    if (v >= points.back().first) return points.back().second;
    // The first point above v: there is one, and one at or below v before it.
    const auto hi = std::upper_bound(points.begin(), points.end(), v,
                                     [](double x, const auto& p) { return x < p.first; });
    const auto lo = hi - 1;
    const double f = (v - lo->first) / (hi->first - lo->first);
    // lo + (hi - lo) f, not lo (1 - f) + hi f: it gives lo's value exactly at lo.
    return lo->second + (hi->second - lo->second) * f;
}

/// The checks both lists share: not empty, values finite and strictly increasing.
/// @a problem(output) names what is wrong with an output value, "" when nothing is.
template <typename Value, typename Problem>
void
validatePoints(const std::vector<std::pair<double, Value>>& points, const std::string& path, Problem problem)
{
    if (points.empty()) throw InputError(path + ": no control points (at least one is needed)");
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string at = path + "[" + std::to_string(i) + "]";
        const double x = points[i].first;
        if (!std::isfinite(x)) throw InputError(at + ": density value " + shortestText(x) + " is not finite");
        if (i > 0 && !(x > points[i - 1].first)) {
            throw InputError(at + ": density value " + shortestText(x) + " is not greater than the previous one (" +
                             shortestText(points[i - 1].first) + "); values must be strictly increasing");
        }
        const std::string wrong = problem(points[i].second);
        if (!wrong.empty()) throw InputError(at + ": " + wrong);
    }
}

bool
isNonNegativeFinite(double c)
{
    return std::isfinite(c) && c >= 0.0;
}

/// Linear RGB of a display (sRGB-encoded) component in [0, 1].
double
srgbToLinear(double encoded)
{
    if (encoded <= kSrgbLinearLimit) return encoded / kSrgbLinearSlope;
    return std::pow((encoded + kSrgbOffset) / (1.0 + kSrgbOffset), kSrgbGamma);
}

/// The message of a nlohmann exception without its "[json.exception.parse_error.101] " tag,
/// on one line.
std::string
jsonMessage(const nlohmann::json::exception& e)
{
    std::string m = e.what();
    const auto tagEnd = m.find("] ");
    if (m.rfind("[json.exception.", 0) == 0 && tagEnd != std::string::npos) m.erase(0, tagEnd + 2);
    std::replace(m.begin(), m.end(), '\n', ' ');
    return m;
}

nlohmann::json
readJsonFile(const std::string& path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
    if (std::filesystem::is_directory(path, ec)) {
        throw InputError(path + ": is a directory, not a ParaView colour map (.json)");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot be read");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        // parse errors say "at line L, column C"; overflowing numbers only quote the number.
        throw InputError(path + ": not valid JSON: " + jsonMessage(e));
    }
}

/// One ParaView point list, checked: @a json at JSON path @a where (for messages) must be an
/// array of numbers, a non-empty multiple of 4, x (the first of each 4) strictly increasing;
/// @a checkValue(value, indexInArray) checks the others.
template <typename CheckValue>
std::vector<std::array<double, kNumbersPerPoint>>
readQuads(const nlohmann::json& json, const std::string& where, CheckValue checkValue)
{
    if (!json.is_array()) throw InputError(where + ": expected an array of numbers");
    if (json.empty() || json.size() % kNumbersPerPoint != 0) {
        throw InputError(where + ": expected a multiple of 4 numbers (at least 4), got " +
                         std::to_string(json.size()));
    }
    std::vector<std::array<double, kNumbersPerPoint>> quads(json.size() / kNumbersPerPoint);
    for (std::size_t i = 0; i < json.size(); ++i) {
        const std::string at = where + "[" + std::to_string(i) + "]";
        if (!json[i].is_number()) throw InputError(at + ": expected a number, got " + json[i].dump());
        const double v = json[i].get<double>();
        const std::size_t point = i / kNumbersPerPoint, component = i % kNumbersPerPoint;
        quads[point][component] = v;
        if (component != 0) {
            checkValue(v, component, at);
        } else if (point > 0 && !(v > quads[point - 1][0])) {
            throw InputError(at + ": x " + shortestText(v) + " is not greater than the previous x (" +
                             shortestText(quads[point - 1][0]) + "); x must be strictly increasing");
        }
    }
    return quads;
}

/// The "Name" of colour map @a map, "" when it has none (or one that is not a string).
std::string
mapName(const nlohmann::json& map)
{
    const auto it = map.find("Name");
    return it != map.end() && it->is_string() ? it->get<std::string>() : std::string();
}

/// The colour map of @a root that @a name picks ("" = the first), and its JSON path prefix:
/// "[K]." in an array of maps, "" when the file holds a single map object instead.
std::pair<const nlohmann::json*, std::string>
pickMap(const nlohmann::json& root, const std::string& path, const std::string& name)
{
    const bool single = root.is_object();
    if (!single && !root.is_array()) {
        throw InputError(path + ": expected an array of colour maps (ParaView's Color Map Editor export)");
    }
    if (root.empty()) throw InputError(path + ": holds no colour map");
    std::ostringstream names;
    const char* sep = "";
    for (std::size_t k = 0; k < (single ? 1 : root.size()); ++k) {
        const nlohmann::json& map = single ? root : root[k];
        const std::string prefix = single ? std::string() : "[" + std::to_string(k) + "]";
        if (!map.is_object()) throw InputError(path + ": " + prefix + ": expected a colour map object");
        if (name.empty() || mapName(map) == name) return {&map, single ? prefix : prefix + "."};
        names << sep << (mapName(map).empty() ? "(unnamed)" : "\"" + mapName(map) + "\"");
        sep = ", ";
    }
    throw InputError(path + ": no colour map named \"" + name + "\" (it holds " + names.str() + ")");
}

} // namespace

openvdb::Vec3d
TransferFunction::colorAt(double v) const
{
    return interpolate(color, v);
}

double
TransferFunction::extinctionAt(double v) const
{
    return interpolate(extinction, v);
}

void
TransferFunction::validate(const std::string& where) const
{
    validatePoints(color, where + ".color", [](const openvdb::Vec3d& c) {
        const bool good = isNonNegativeFinite(c[0]) && isNonNegativeFinite(c[1]) && isNonNegativeFinite(c[2]);
        if (good) return std::string();
        return "colour (" + shortestText(c[0]) + ", " + shortestText(c[1]) + ", " + shortestText(c[2]) + ") must be finite and >= 0";
    });
    validatePoints(extinction, where + ".extinction", [](double sigma) {
        if (isNonNegativeFinite(sigma)) return std::string();
        return "extinction " + shortestText(sigma) + " must be finite and >= 0";
    });
}

TransferFunction
TransferFunction::fromParaViewFile(const std::string& path, const std::string& name, double extinctionScale)
{
    if (!isNonNegativeFinite(extinctionScale)) {
        throw InputError(path + ": extinction scale " + shortestText(extinctionScale) + " must be finite and >= 0");
    }
    const nlohmann::json root = readJsonFile(path);
    const auto [map, prefix] = pickMap(root, path, name);
    const std::string where = path + ": " + prefix;

    TransferFunction tf;
    const auto rgbPoints = map->find("RGBPoints");
    if (rgbPoints == map->end()) {
        // e.g. a categorical map, which has "IndexedColors" instead.
        throw InputError(where + "RGBPoints: missing (a map without it cannot be used)");
    }
    const auto colors = readQuads(*rgbPoints, where + "RGBPoints", [](double c, std::size_t, const std::string& at) {
        if (!(c >= 0.0 && c <= 1.0)) throw InputError(at + ": colour component " + shortestText(c) + " is outside [0, 1]");
    });
    for (const auto& q : colors) {
        tf.color.emplace_back(q[0], openvdb::Vec3d(srgbToLinear(q[1]), srgbToLinear(q[2]), srgbToLinear(q[3])));
    }

    // Opacity points: only x and opacity are used, so the opacity is linear between points
    // (ParaView's midpoint and sharpness, which bend that curve, are ignored).
    const auto points = map->find("Points");
    if (points == map->end()) return tf;
    constexpr std::size_t kOpacity = 1;
    const auto opacities =
        readQuads(*points, where + "Points", [](double v, std::size_t component, const std::string& at) {
            if (component == kOpacity && !(v >= 0.0 && v <= 1.0)) {
                throw InputError(at + ": opacity " + shortestText(v) + " is outside [0, 1]");
            }
        });
    for (const auto& q : opacities) tf.extinction.emplace_back(q[0], q[kOpacity] * extinctionScale);
    return tf;
}

} // namespace zeta
