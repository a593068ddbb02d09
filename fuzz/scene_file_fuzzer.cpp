/// @file scene_file_fuzzer.cpp
/// @brief libFuzzer: the input as a scene file (.json), parsed with every check it has.
/// Bad input must be an InputError naming the JSON path; anything else escaping is a find.

#include "zeta/error.h"
#include "zeta/scene_file.h"

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const std::string path = "/tmp/zeta-fuzz-" + std::to_string(::getpid()) + ".json";
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    try {
        zeta::loadSceneFile(path);
    } catch (const zeta::InputError&) {
    }
    return 0;
}
