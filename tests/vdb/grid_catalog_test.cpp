/// @file grid_catalog_test.cpp
/// @brief `zeta info`'s text made in the reader's child (the grids built there alone) is the
/// text zeta makes of the grids it reads itself; a file the child refuses is refused.

#include "vdb/grid_catalog.h"

#include "support/test_volumes.h"
#include "zeta/error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace zeta {
namespace grid_catalog_test {

/// Sandboxed reads on for one test; made first, while the test process has one thread.
struct SandboxedReads {
    SandboxedReads() { setSandboxedReads(true); }
    ~SandboxedReads() { setSandboxedReads(false); }
};

TEST(GridCatalog, TheChildsDescriptionIsTheOneMadeHere)
{
    const SandboxedReads sandboxed;
    int files = 0;
    for (const char* name : {"smoke1.vdb", "usd_density_heat.vdb", "sphere_levelset.vdb"}) {
        const std::string path = std::string(ZETA_SHARED_ASSETS) + "/" + name;
        if (!std::filesystem::exists(path)) continue;
        const std::optional<std::string> child = describeInSandbox(path);
        ASSERT_TRUE(child) << name;
        // The catalog of the hand-over: the grids as zeta builds them from the same read.
        EXPECT_EQ(*child, describeCatalog(GridCatalog(path))) << name;
        EXPECT_NE(child->find("grid '"), std::string::npos) << name;
        ++files;
    }
    if (files == 0) GTEST_SKIP() << "no real files in " << ZETA_SHARED_ASSETS;
}

TEST(GridCatalog, AFileTheChildRefusesIsRefused)
{
    const SandboxedReads sandboxed;
    const std::string path = ::testing::TempDir() + "grid_catalog_test_notes.vdb";
    std::ofstream(path) << "not a volume\n";
    try {
        describeInSandbox(path);
        FAIL() << "a text file was described";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("grid_catalog_test_notes.vdb: not a readable VDB file"), std::string::npos)
            << e.what();
    }
    std::filesystem::remove(path);
}

TEST(GridCatalog, WithoutAReaderProcessTheCallerDescribes)
{
    setSandboxedReads(false);
    const std::string path = std::string(ZETA_SHARED_ASSETS) + "/smoke1.vdb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
    EXPECT_FALSE(describeInSandbox(path));
}

} // namespace grid_catalog_test
} // namespace zeta
