/// @file options.cpp
/// @brief zeta/options.h: the name tables' lists.

#include "zeta/options.h"

namespace zeta {

std::string
joinNames(const std::vector<std::string>& names, std::string_view last)
{
    std::string out;
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (k > 0) out += k + 1 == names.size() ? std::string(last) : std::string(", ");
        out += names[k];
    }
    return out;
}

bool
vdbRenderShadowCache(const std::string& where, const std::string& model, const std::string& name)
{
    const ShadowMode mode = parseChoice<ShadowMode>(where, name);
    if (mode == ShadowMode::Map) throw InputError(where + ": map is not a mode of " + model + ": give exact or cache");
    return mode == ShadowMode::Cache;
}

bool
isAovName(std::string_view name)
{
    for (auto n : kAovNames) {
        if (n == name) return true;
    }
    return false;
}

std::vector<std::string>
aovNames()
{
    return {kAovNames.begin(), kAovNames.end()};
}

} // namespace zeta
