#pragma once
/// @file cli_runner.h
/// @brief Running the real `zeta` executable (ZETA_EXE) or another program as a user would,
/// and the checks and file helpers the CLI tests share.

#include "zeta/image.h"

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace zeta::test {

using Seconds = std::chrono::seconds;

/// Long enough for any run of the CLI tests on a slow machine; a hang shows as a failure.
constexpr Seconds kRunTimeout{20};

/// The exit code for bad input (see src/cli/main.cpp).
constexpr int kExitBadInput = 2;

/// @brief How one run of a program ended, with everything it printed.
struct RunResult {
    int exitCode = -1;     ///< valid when the process exited normally
    int signal = 0;        ///< the signal that ended it, 0 if it exited
    bool timedOut = false; ///< killed by us after the timeout
    std::string out, err;
};

std::ostream& operator<<(std::ostream& os, const RunResult& r);

/// @brief Run the program @a exe with @a args (no shell: arguments pass through verbatim),
/// capturing stdout and stderr separately; kill it after @a timeout.
RunResult runProgram(const std::string& exe, const std::vector<std::string>& args, Seconds timeout = kRunTimeout);

/// runProgram(ZETA_EXE, @a args, @a timeout).
RunResult runZeta(const std::vector<std::string>& args, Seconds timeout = kRunTimeout);

/// The shared smoke plume, ZETA_SHARED_ASSETS/smoke1.vdb.
std::string smokePath();

std::vector<char> readBytes(const std::string& path);
void writeBytes(const std::string& path, const std::vector<char>& bytes);

/// Names of the entries of @a folder (files, folders, hidden ones too), sorted.
std::vector<std::string> listFolder(const std::string& folder);

/// An atomic writer's temporary file (see src/image/atomic_file.cpp).
bool isTempFile(const std::string& name);

/// Temporary files left in @a folder (an atomic write must never leave one).
std::vector<std::string> tempFilesIn(const std::string& folder);

/// What a crash, an uncaught exception or an abort prints.
bool looksLikeCrash(const std::string& err);

/// @brief A refusal as main.cpp promises it: exit 2, exactly one line on stderr containing
/// @a key, nothing on stdout, no crash.
void expectRefusal(const RunResult& r, const std::string& key);

/// A run that succeeded: exit 0, no crash output.
void expectSuccess(const RunResult& r);

/// The value of EXR string attribute @a key, "" if absent.
std::string metadataValue(const Image& image, const std::string& key);

/// Every PNG begins with these eight bytes.
constexpr std::array<unsigned char, 8> kPngSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
/// Byte offset of the IHDR width and height (big-endian) after signature, length and type.
constexpr std::size_t kPngWidthOffset = 16, kPngHeightOffset = 20;

std::uint32_t bigEndian32(const std::vector<char>& bytes, std::size_t at);

/// The file at @a path is a PNG of @a width x @a height (signature and IHDR size).
void expectPng(const std::string& path, int width, int height);

} // namespace zeta::test
