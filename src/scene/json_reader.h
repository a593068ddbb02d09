#pragma once
/// @file json_reader.h
/// @brief Strict reading of a JSON document for the scene file: every value with the JSON
/// path it sits at, so each message names the file and the path ("scene.json:
/// lights[1].color: expected 3 numbers, got an array of 2"); no coercion, finite numbers in
/// stated ranges, keys checked against the schema, repeated keys refused.

#include "zeta/error.h"
#include "zeta/options.h"

#include <nlohmann/json.hpp>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zeta::scene_json {

using nlohmann::json;

/// Longest string value quoted in a message; a longer one is cut and ends in "...".
constexpr std::size_t kMaxQuoted = 40;
constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void failAt(const std::string& source, const std::string& path, const std::string& problem);

std::string memberPath(const std::string& path, std::string_view key);

/// "a, b, c"
template <class Names>
std::string
joined(const Names& names)
{
    std::string text;
    for (std::string_view name : names) text.append(text.empty() ? "" : ", ").append(name);
    return text;
}

/// How a value shows in a message: scalars as written (long strings cut), containers by kind.
std::string shown(const json& v);

/// A JSON value and where it sits in the scene file, for messages.
struct Node {
    const json& value;
    const std::string& source;  ///< the file name every message starts with
    std::string path;           ///< e.g. "lights[1].color"; empty for the whole document

    [[noreturn]] void fail(const std::string& problem) const { failAt(source, path, problem); }
    [[noreturn]] void expected(const std::string& what) const { fail("expected " + what + ", got " + shown(value)); }
    [[noreturn]] void failMember(std::string_view key, const std::string& problem) const
    {
        failAt(source, memberPath(path, key), problem);
    }

    Node item(std::size_t i) const { return {value[i], source, path + "[" + std::to_string(i) + "]"}; }
    /// Fails unless this is an array of @a size values (any size when 0).
    void requireArray(const std::string& what, std::size_t size = 0) const
    {
        if (!value.is_array() || (size > 0 && value.size() != size)) expected(what);
    }
    /// Fails unless this is an object whose keys are all among @a known.
    void requireObject(std::initializer_list<std::string_view> known) const
    {
        if (!value.is_object()) expected("an object");
        for (const auto& [key, member] : value.items()) {
            if (std::find(known.begin(), known.end(), key) == known.end()) {
                failMember(key, "unknown key (known: " + joined(known) + ")");
            }
        }
    }
    /// The member @a key of this object, if it holds one.
    std::optional<Node> get(std::string_view key) const
    {
        const auto it = value.find(key);
        if (it == value.end()) return std::nullopt;
        return Node{*it, source, memberPath(path, key)};
    }
    Node require(std::string_view key) const
    {
        const auto member = get(key);
        if (!member) failMember(key, "required");
        return *member;
    }
};

std::string numberText(double v);

/// An interval of allowed values, each end open or closed.
struct Range {
    double lo, hi;
    bool loOpen, hiOpen;

    bool contains(double v) const { return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi); }
    /// e.g. "(-1, 1)", "[0, inf)"
    std::string text() const
    {
        return (loOpen ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + (hiOpen ? ")" : "]");
    }
};
constexpr Range kAnyNumber{-kInf, kInf, true, true};
constexpr Range kNonNegative{0.0, kInf, false, true};
constexpr Range kPositive{0.0, kInf, true, true};
constexpr Range kFraction{0.0, 1.0, false, true};
constexpr Range kAnisotropy{-1.0, 1.0, true, true};
constexpr Range kFieldOfView{0.0, 180.0, true, true};

double readNumber(const Node& n, const Range& range = kAnyNumber);

long long readInteger(const Node& n, long long lo, long long hi);

std::uint64_t readSeed(const Node& n);

bool readBool(const Node& n);

std::string readString(const Node& n);

/// The value of the choice (zeta/options.h) whose name the string @a n holds.
template <class E>
E
readChoice(const Node& n)
{
    if (n.value.is_string()) {
        if (const auto v = choiceNamed<E>(n.value.get_ref<const std::string&>())) return *v;
    }
    std::vector<std::string> names;
    for (const auto& c : Choices<E>::entries) names.push_back(std::string("\"").append(c.name).append("\""));
    n.expected("one of " + joined(names));
}

openvdb::Vec3d readVec3(const Node& n, const Range& range = kAnyNumber);

/// A direction or up vector: one that can be normalized.
openvdb::Vec3d readDirection(const Node& n);

/// [r, g, b] or one number meaning grey; every component >= 0.
openvdb::Vec3d readColor(const Node& n);

/// @brief 4 rows of 4 numbers, row-major, in OpenVDB's row-vector convention: an affine,
/// invertible world transform.
openvdb::Mat4d readTransform(const Node& n);

/// @brief @a text parsed, a repeated key refused with its JSON path; a syntax error named by
/// line and column. @throw InputError starting with @a source.
json parseJson(const std::string& text, const std::string& source);

} // namespace zeta::scene_json
