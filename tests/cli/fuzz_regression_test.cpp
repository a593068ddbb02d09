/// @file fuzz_regression_test.cpp
/// @brief Every .vdb a fuzzer found (fuzz/findings/vdb_render/), run through the CLI as a user
/// would meet it: `zeta info` and both render models give a valid image or exit 2 with one
/// line, within the corruption corpus's bound of 10 s. (ctest's FuzzReplay.* replays the same
/// files through the fuzz harnesses themselves.)

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace zeta::test {
namespace fuzz_regression_test {

namespace fs = std::filesystem;

/// The bound the fuzzers run under (tools/fuzz.sh -timeout=10) and the corruption corpus keeps.
constexpr Seconds kFindingTimeout{10};

/// A run that ends as the issue asks: exit 0 with @a out a finite image, or a one-line refusal.
void
expectRenderedOrRefused(const RunResult& r, const std::string& what, const std::string& out)
{
    ASSERT_FALSE(r.timedOut) << what << ": over " << kFindingTimeout.count() << " s";
    ASSERT_EQ(r.signal, 0) << what << ": " << r;
    ASSERT_FALSE(looksLikeCrash(r.err)) << what << ": " << r;
    if (r.exitCode == kExitBadInput) {
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
        if (!out.empty()) EXPECT_FALSE(fs::exists(out)) << what;
        return;
    }
    ASSERT_EQ(r.exitCode, 0) << what << ": " << r;
    if (out.empty()) return;
    const Image image = readExr(out);
    for (float v : image.rgba) ASSERT_TRUE(std::isfinite(v)) << what << ": a non-finite pixel";
}

TEST(FuzzRegressionCli, EveryVdbFindingRendersOrIsRefusedInOneLine)
{
    const fs::path findings = fs::path(ZETA_SOURCE_DIR) / "fuzz" / "findings" / "vdb_render";
    ASSERT_TRUE(fs::is_directory(findings)) << findings;
    const std::string dir = scratchFolder(), out = dir + "/out.exr";
    int files = 0;
    for (const auto& entry : fs::directory_iterator(findings)) {
        const std::string in = entry.path().string(), name = entry.path().filename().string();
        ++files;
        expectRenderedOrRefused(runZeta({"info", in}, kFindingTimeout), name + ", info", "");
        for (const char* model : {"zeta", "vdb_render"}) {
            fs::remove(out);
            const RunResult r = runZeta({"render", in, "-o", out, "--res", "16x12", "--model", model}, kFindingTimeout);
            expectRenderedOrRefused(r, name + ", --model " + model, out);
            EXPECT_TRUE(tempFilesIn(dir).empty()) << name;
        }
    }
    EXPECT_GE(files, 2);
}

} // namespace fuzz_regression_test
} // namespace zeta::test
