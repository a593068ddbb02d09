#include "cli/option_parsing.h"

#include "zeta/error.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace zeta::cli {

namespace {

std::vector<std::string>
split(const std::string& text, char sep)
{
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = text.find(sep, start);
        parts.push_back(text.substr(start, end - start));
        if (end == std::string::npos) return parts;
        start = end + 1;
    }
}

[[noreturn]] void
bad(const std::string& option, const std::string& text, const std::string& expected)
{
    throw InputError(option + " '" + text + "': expected " + expected);
}

} // namespace

double
parseNumber(const std::string& option, const std::string& text)
{
    double v = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (text.empty() || ec != std::errc() || ptr != end) bad(option, text, "a number");
    if (!std::isfinite(v)) bad(option, text, "a finite number");
    return v;
}

int
parseInt(const std::string& option, const std::string& text, int lo, int hi)
{
    long long v = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (text.empty() || ec != std::errc() || ptr != end) bad(option, text, "an integer");
    if (v < lo || v > hi) bad(option, text, "an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
    return int(v);
}

std::uint64_t
parseUint64(const std::string& option, const std::string& text)
{
    std::uint64_t v = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (text.empty() || ec != std::errc() || ptr != end) bad(option, text, "a non-negative integer");
    return v;
}

openvdb::Vec3d
parseVec3(const std::string& option, const std::string& text)
{
    const auto parts = split(text, ',');
    if (parts.size() != 3) bad(option, text, "three numbers X,Y,Z");
    openvdb::Vec3d v;
    for (int i = 0; i < 3; ++i) {
        double x = 0.0;
        const char* end = parts[i].data() + parts[i].size();
        const auto [ptr, ec] = std::from_chars(parts[i].data(), end, x);
        if (parts[i].empty() || ec != std::errc() || ptr != end || !std::isfinite(x)) {
            bad(option, text, "three finite numbers X,Y,Z");
        }
        v[i] = x;
    }
    return v;
}

std::pair<int, int>
parseResolution(const std::string& option, const std::string& text)
{
    const auto parts = split(text, 'x');
    if (parts.size() != 2) bad(option, text, "WIDTHxHEIGHT, e.g. 640x480");
    const int w = parseInt(option, parts[0], 1, std::numeric_limits<int>::max());
    const int h = parseInt(option, parts[1], 1, std::numeric_limits<int>::max());
    return {w, h};
}

std::vector<double>
parseNumberList(const std::string& option, const std::string& text)
{
    std::vector<double> values;
    for (const std::string& part : split(text, ',')) {
        double v = 0.0;
        const char* end = part.data() + part.size();
        const auto [ptr, ec] = std::from_chars(part.data(), end, v);
        if (part.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
            bad(option, text, "finite numbers separated by commas, e.g. 1,0.5,0.25");
        }
        values.push_back(v);
    }
    return values;
}

std::string
formatNumber(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

} // namespace zeta::cli
