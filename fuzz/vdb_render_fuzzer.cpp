/// @file vdb_render_fuzzer.cpp
/// @brief libFuzzer: the input as a .vdb file, loaded and rendered at 8x6 by both models.
/// Bad input must be an InputError; anything else escaping, or a sanitizer report, is a find.

#include "vdb/grid_catalog.h"
#include "zeta/zeta.h"

#include <pthread.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

/// The sanitizers' hook (weak: absent from the replay build, which has none).
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    // As in the CLI: OpenVDB 10's reader overruns its buffer on some damaged chunk sizes;
    // the sandboxed first read takes that, so the fuzzer looks at zeta's code.
    // Why the fork handler: the sandbox's reader process and its children are copies of this
    // process, libFuzzer's death callback included, which would save a reader crash that the
    // child exists to take as a crash of the harness.
    // The handler comes first: turning sandboxed reads on forks the reader process.
    static const bool initialized = (::pthread_atfork(nullptr, nullptr,
                                                      [] {
                                                          if (__sanitizer_set_death_callback)
                                                              __sanitizer_set_death_callback(nullptr);
                                                      }),
                                     zeta::setSandboxedReads(true), true);
    (void)initialized;
    // OpenVDB reads files by path: one scratch file per fuzzing process.
    static const std::string path = "/tmp/zeta-fuzz-" + std::to_string(::getpid()) + ".vdb";
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    zeta::RenderJob job;
    job.scene.volume.file = path;
    job.scene.volume.sanitize = true;  // reach the renderer with whatever values the file holds
    job.scene.settings.width = 8;
    job.scene.settings.height = 6;
    job.scene.settings.threads = 1;
    try {
        zeta::render(job);
    } catch (const zeta::InputError&) {
    }
    job.model = zeta::Model::VdbRender;
    job.vdbRender.width = 8;
    job.vdbRender.height = 6;
    job.vdbRender.threads = 1;
    try {
        zeta::render(job);
    } catch (const zeta::InputError&) {
    }
    return 0;
}
