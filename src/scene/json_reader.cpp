/// @file json_reader.cpp
/// @brief zeta's strict JSON reading (json_reader.h).

#include "scene/json_reader.h"

#include <charconv>
#include <cmath>
#include <set>

namespace zeta::scene_json {

namespace {

/// A volume transform is refused as singular when the determinant of its 3x3 part is below
/// this fraction of the product of its row lengths (1 for a rotation with any scale, 0 for a
/// singular matrix): its inverse, which takes world rays to index space, would keep few digits.
constexpr double kMinRelativeDeterminant = 1e-12;

/// Names the JSON path of a repeated key while the document is parsed (nlohmann would keep
/// the last value of a repeated key without a word).
class DuplicateKeyCheck {
public:
    explicit DuplicateKeyCheck(const std::string& source) : mSource(source) {}

    bool operator()(int /*depth*/, json::parse_event_t event, json& parsed)
    {
        using Event = json::parse_event_t;
        if (event == Event::object_start || event == Event::array_start) {
            mLevels.push_back({event == Event::array_start});
        } else if (event == Event::key) {
            Level& level = mLevels.back();
            level.key = parsed.get<std::string>();
            if (!level.keys.insert(level.key).second) failAt(mSource, path(), "duplicate key");
        } else {
            // A value or a whole object or array is done: the array holding it moves on.
            if (event != Event::value) mLevels.pop_back();
            if (!mLevels.empty() && mLevels.back().array) ++mLevels.back().index;
        }
        return true;
    }

private:
    /// An open object (its keys so far, the current one last) or array (the current index).
    struct Level {
        bool array;
        std::size_t index = 0;
        std::string key{};
        std::set<std::string> keys{};
    };

    std::string path() const
    {
        std::string p;
        for (const Level& level : mLevels) {
            p = level.array ? p + "[" + std::to_string(level.index) + "]" : memberPath(p, level.key);
        }
        return p;
    }

    std::string mSource;
    std::vector<Level> mLevels;
};

} // namespace

[[noreturn]] void
failAt(const std::string& source, const std::string& path, const std::string& problem)
{
    throw InputError(source + ": " + (path.empty() ? "" : path + ": ") + problem);
}

std::string
memberPath(const std::string& path, std::string_view key)
{
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string
shown(const json& v)
{
    if (v.is_array()) return "an array of " + std::to_string(v.size());
    if (v.is_object()) return "an object";
    std::string text = v.dump(-1, ' ', false, json::error_handler_t::replace);
    if (v.is_string() && text.size() > kMaxQuoted) text = text.substr(0, kMaxQuoted) + "...";
    return text;
}

std::string
numberText(double v)
{
    char buffer[32];  // room for the shortest form of any double (at most 24 characters)
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

double
readNumber(const Node& n, const Range& range)
{
    if (!n.value.is_number()) n.expected("a number");
    const double v = n.value.get<double>();
    if (!std::isfinite(v)) n.fail("expected a finite number");
    if (!range.contains(v)) n.fail(shown(n.value) + " is out of range " + range.text());
    return v;
}

long long
readInteger(const Node& n, long long lo, long long hi)
{
    if (!n.value.is_number_integer()) n.expected("an integer");
    // Unsigned values past long long's range are past every upper bound here.
    const bool huge = n.value.is_number_unsigned() &&
                      n.value.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<long long>::max());
    const long long v = huge ? std::numeric_limits<long long>::max() : n.value.get<long long>();
    if (v < lo || v > hi) {
        n.fail(shown(n.value) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return v;
}

std::uint64_t
readSeed(const Node& n)
{
    // A document built in C++ holds small non-negative integers as signed ones.
    const bool ok = n.value.is_number_unsigned() || (n.value.is_number_integer() && n.value.get<long long>() >= 0);
    if (!ok) n.expected("a non-negative integer");
    return n.value.get<std::uint64_t>();
}

bool
readBool(const Node& n)
{
    if (!n.value.is_boolean()) n.expected("true or false");
    return n.value.get<bool>();
}

std::string
readString(const Node& n)
{
    if (!n.value.is_string() || n.value.get_ref<const std::string&>().empty()) n.expected("a non-empty string");
    return n.value.get<std::string>();
}

openvdb::Vec3d
readVec3(const Node& n, const Range& range)
{
    n.requireArray("3 numbers", 3);
    return openvdb::Vec3d(readNumber(n.item(0), range), readNumber(n.item(1), range), readNumber(n.item(2), range));
}

openvdb::Vec3d
readDirection(const Node& n)
{
    const openvdb::Vec3d v = readVec3(n);
    if (!(v.length() > 0.0)) n.fail("expected a non-zero vector, got " + n.value.dump());
    return v;
}

openvdb::Vec3d
readColor(const Node& n)
{
    if (n.value.is_number()) return openvdb::Vec3d(readNumber(n, kNonNegative));
    if (!n.value.is_array()) n.expected("a number or 3 numbers");
    return readVec3(n, kNonNegative);
}

openvdb::Mat4d
readTransform(const Node& n)
{
    n.requireArray("4 rows of 4 numbers", 4);
    openvdb::Mat4d m;
    for (int r = 0; r < 4; ++r) {
        const Node row = n.item(r);
        row.requireArray("4 numbers", 4);
        for (int c = 0; c < 4; ++c) m(r, c) = readNumber(row.item(c));
    }
    // Row vectors times the matrix: an affine map has (0, 0, 0, 1) as its last column.
    if (m(0, 3) != 0.0 || m(1, 3) != 0.0 || m(2, 3) != 0.0 || m(3, 3) != 1.0) {
        n.fail("not affine: the last column must be 0, 0, 0, 1 (the translation goes in the last row)");
    }
    const openvdb::Mat3d linear = m.getMat3();
    const double rowLengths = linear.row(0).length() * linear.row(1).length() * linear.row(2).length();
    if (!(std::abs(linear.det()) > kMinRelativeDeterminant * rowLengths)) n.fail("not invertible");
    return m;
}

json
parseJson(const std::string& text, const std::string& source)
{
    try {
        return json::parse(text, DuplicateKeyCheck(source));
    } catch (const json::parse_error& e) {
        // e.byte counts the characters read, the offending one last.
        const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
        const std::string_view before(text.data(), at);
        const std::size_t line = 1 + std::count(before.begin(), before.end(), '\n');
        const std::size_t lastNewline = before.rfind('\n');
        const std::size_t column = lastNewline == std::string_view::npos ? at + 1 : at - lastNewline;
        // What nlohmann says after "[json.exception.parse_error.101] parse error at line L, column C: ".
        const std::string what = e.what();
        const std::size_t colon = what.find(": ", what.find("column "));
        throw InputError(source + ": line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                         (colon == std::string::npos ? what : what.substr(colon + 2)));
    } catch (const json::exception& e) {
        // Others (a number too large for a double) carry no position; drop the "[json.exception...] " tag.
        const std::string what = e.what();
        const std::size_t tagEnd = what.find("] ");
        throw InputError(source + ": " + (tagEnd == std::string::npos ? what : what.substr(tagEnd + 2)));
    }
}

} // namespace zeta::scene_json
