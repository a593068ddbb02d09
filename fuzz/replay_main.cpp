/// @file replay_main.cpp
/// @brief A harness without libFuzzer: runs LLVMFuzzerTestOneInput once on each file named
/// on the command line, so every finding (and every seed) is a regression test built by any
/// compiler, sanitized when the build is (ZETA_SANITIZE).
/// Exit 0 when every input passed within the bound; a sanitizer report, an escaping
/// exception or an abort ends the process as it would end a fuzzing run.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

/// The bound tools/fuzz.sh gives libFuzzer (-timeout=10): longer is a hang. Times
/// ZETA_TIME_SCALE, the sanitized builds' slowdown (CMake sets it).
constexpr double kInputTimeoutSeconds = 10.0 * ZETA_TIME_SCALE;

} // namespace

int
main(int argc, char** argv)
{
    int failures = 0;
    for (int i = 1; i < argc; ++i) {
        std::ifstream in(argv[i], std::ios::binary);
        if (!in) {
            std::fprintf(stderr, "replay: %s: cannot open\n", argv[i]);
            ++failures;
            continue;
        }
        const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        const auto start = std::chrono::steady_clock::now();
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const bool slow = seconds > kInputTimeoutSeconds;
        std::printf("replay: %s: %zu bytes, %.3f s%s\n", argv[i], bytes.size(), seconds, slow ? " (over the bound)" : "");
        failures += slow;
    }
    std::printf("replay: %d inputs, %d failed\n", argc - 1, failures);
    return failures == 0 ? 0 : 1;
}
