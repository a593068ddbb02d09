#pragma once
/// @file format.h
/// @brief Values as messages and metadata print them: "x,y,z" or "(x,y,z)" for vectors, ostream's
/// default for numbers, "[x,y,z] -> [x,y,z] (WxHxD)" for index boxes.

#include <openvdb/openvdb.h>

#include <sstream>
#include <string>

namespace zeta {

inline std::string
str(const openvdb::Vec3d& v)
{
    std::ostringstream os;
    os << v[0] << "," << v[1] << "," << v[2];
    return os.str();
}

/// "(x,y,z)", the parts joined by @a separator.
inline std::string
tuple(const openvdb::Vec3d& v, const char* separator = ",")
{
    std::ostringstream os;
    os << "(" << v[0] << separator << v[1] << separator << v[2] << ")";
    return os.str();
}

/// An inclusive index box with its size, or "empty".
inline std::string
boxText(const openvdb::CoordBBox& b)
{
    if (b.empty()) return "empty";
    std::ostringstream os;
    os << "[" << b.min().x() << "," << b.min().y() << "," << b.min().z() << "] -> [" << b.max().x() << ","
       << b.max().y() << "," << b.max().z() << "] (" << b.dim().x() << "x" << b.dim().y() << "x" << b.dim().z() << ")";
    return os.str();
}

template <typename T>
std::string
str(T v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

} // namespace zeta
