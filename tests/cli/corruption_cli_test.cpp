/// @file corruption_cli_test.cpp
/// @brief A corruption corpus made from every real file: truncated at 16 points, a byte
/// flipped at 32 seeded places, 4 KiB blocks zeroed, a wrong grid type in the header. Every
/// copy renders to a valid image or is refused with exit 2 and one line; never a signal,
/// never more than 10 s, never a file left behind on refusal. One test a real file.

#include "support/cli_runner.h"
#include "support/test_volumes.h"
#include "zeta/image_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <random>

namespace zeta::test {
namespace corruption_cli_test {

namespace fs = std::filesystem;

/// The bound on one damaged file.
constexpr Seconds kDamagedTimeout{10};
constexpr int kTruncations = 16, kFlips = 32, kZeroedBlocks = 8;
constexpr std::size_t kBlock = 4096;

struct Damaged {
    std::string what;
    std::vector<char> bytes;
};

std::vector<Damaged>
corpusOf(const std::vector<char>& original, unsigned seed)
{
    std::vector<Damaged> corpus;
    const std::size_t n = original.size();
    for (int k = 0; k < kTruncations; ++k) {
        // From the empty file through the header to just short of the end.
        const std::size_t at = k < 4 ? std::size_t(k) * 8 : std::size_t(double(n) * std::pow(double(k) / kTruncations, 2.0));
        corpus.push_back({"truncated at " + std::to_string(at), {original.begin(), original.begin() + std::ptrdiff_t(std::min(at, n - 1))}});
    }
    std::mt19937 random(seed);
    std::uniform_int_distribution<std::size_t> place(0, n - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int k = 0; k < kFlips; ++k) {
        Damaged d{"", original};
        const std::size_t at = place(random);
        d.bytes[at] = char(d.bytes[at] ^ char(1 + byte(random) % 255));
        d.what = "byte " + std::to_string(at) + " changed";
        corpus.push_back(std::move(d));
    }
    for (int k = 0; k < kZeroedBlocks; ++k) {
        Damaged d{"", original};
        const std::size_t at = (n / kZeroedBlocks) * std::size_t(k);
        std::fill(d.bytes.begin() + std::ptrdiff_t(at), d.bytes.begin() + std::ptrdiff_t(std::min(n, at + kBlock)), 0);
        d.what = "4 KiB zeroed at " + std::to_string(at);
        corpus.push_back(std::move(d));
    }
    // The first tree type in the header, float to int32 (same length).
    const std::string from = "Tree_float_5_4_3", to = "Tree_int32_5_4_3";
    const auto it = std::search(original.begin(), original.end(), from.begin(), from.end());
    if (it != original.end()) {
        Damaged d{"grid type float -> int32", original};
        std::copy(to.begin(), to.end(), d.bytes.begin() + (it - original.begin()));
        corpus.push_back(std::move(d));
    }
    return corpus;
}

/// The real files, sorted: one test each, so that ctest runs them side by side.
std::vector<std::string>
realFiles()
{
    std::vector<std::string> files;
    if (!fs::is_directory(ZETA_SHARED_ASSETS)) return files;
    for (const auto& entry : fs::directory_iterator(ZETA_SHARED_ASSETS)) {
        if (entry.path().extension() == ".vdb") files.push_back(entry.path().filename().string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

class CorruptionCli : public ::testing::TestWithParam<std::string> {};

TEST_P(CorruptionCli, EveryDamagedCopyRendersOrIsRefusedInOneLine)
{
    const std::string name = GetParam();
    const std::vector<std::string> files = realFiles();
    const auto position = std::find(files.begin(), files.end(), name);
    ASSERT_NE(position, files.end());
    const unsigned seed = 20261215u + unsigned(position - files.begin());
    const std::string dir = scratchFolder();
    int refused = 0, rendered = 0;
    const bool levelSet = name.find("levelset") != std::string::npos;
    for (const Damaged& d : corpusOf(readBytes(std::string(ZETA_SHARED_ASSETS) + "/" + name), seed)) {
        const std::string what = name + ", " + d.what;
        const std::string in = dir + "/damaged.vdb", out = dir + "/out.exr";
        writeBytes(in, d.bytes);
        fs::remove(out);
        std::vector<std::string> args{"render", in, "-o", out, "--res", "16x12"};
        if (levelSet) args.push_back("--from-level-set");
        const RunResult r = runZeta(args, kDamagedTimeout);
        ASSERT_FALSE(r.timedOut) << what << ": over " << kDamagedTimeout.count() << " s";
        ASSERT_EQ(r.signal, 0) << what << ": " << r;
        ASSERT_FALSE(looksLikeCrash(r.err)) << what << ": " << r;
        if (r.exitCode == 0) {
            ++rendered;
            const Image image = readExr(out);
            EXPECT_EQ(image.width, 16) << what;
            for (float v : image.rgba) ASSERT_TRUE(std::isfinite(v)) << what << ": a non-finite pixel";
        } else {
            ++refused;
            ASSERT_EQ(r.exitCode, kExitBadInput) << what << ": " << r;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
            EXPECT_FALSE(fs::exists(out)) << what;
        }
        EXPECT_TRUE(tempFilesIn(dir).empty()) << what;
    }
    std::cout << "[ corpus   ] " << name << ": " << rendered << " damaged copies rendered, " << refused << " refused"
              << std::endl;
    EXPECT_GT(refused, 0);
}

/// Each real file's name as its test's: letters, digits and '_' only.
std::string
testNameOf(const ::testing::TestParamInfo<std::string>& info)
{
    std::string name = fs::path(info.param).stem().string();
    for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    return name;
}

INSTANTIATE_TEST_SUITE_P(RealFiles, CorruptionCli, ::testing::ValuesIn(realFiles()), testNameOf);
// Without ../shared there is no file to damage (CorruptionCliCorpus says so).
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CorruptionCli);

TEST(CorruptionCliCorpus, HoldsTheFourRealFiles)
{
    if (!fs::is_directory(ZETA_SHARED_ASSETS)) GTEST_SKIP() << ZETA_SHARED_ASSETS << " is not here";
    EXPECT_GE(realFiles().size(), 4u);
}

} // namespace corruption_cli_test
} // namespace zeta::test
