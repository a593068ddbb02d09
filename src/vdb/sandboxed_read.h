#pragma once
/// @file sandboxed_read.h
/// @brief Running a file's first read in a throwaway child process, so that a damaged file
/// which crashes or exhausts OpenVDB's reader is refused instead of taking zeta down.

#include <functional>
#include <string>

namespace zeta {

/// @brief The largest single memory mapping the sandboxed read may make, in bytes.
/// @details Why a cap: OpenVDB sizes strings and compressed chunks by what the file claims
/// before it reads them, so a damaged length (up to 4 GiB) is allocated and zeroed, which
/// takes seconds and gigabytes before the short read is noticed. No leaf buffer, node, chunk
/// or string of a sound file comes near this.
constexpr unsigned long long kMaxSandboxedMapping = 256ull << 20;

/// @brief Run @a read in a forked child and report how it ended.
/// @param read returns "" on success or the one-line reason the file cannot be read (the
/// message of the InputError the caller would throw).
/// @return "" if the child read the file; otherwise the reason: @a read's own message, or
/// a line naming @a path saying the reader crashed (a signal, a sanitizer's exit) or ran out
/// of memory under the cap. The child maps at most kMaxSandboxedMapping at once (on Linux
/// x86-64 and AArch64, by a seccomp filter; elsewhere without a cap).
/// If no child can be forked, returns "" (the caller reads in-process, unsandboxed).
std::string readInChild(const std::string& path, const std::function<std::string()>& read);

} // namespace zeta
