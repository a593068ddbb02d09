# libFuzzer harnesses (tools/fuzz.sh): configured with clang (Debian's clang-14 and
# libclang-rt-14-dev) and -DZETA_FUZZ=ON, which instruments every target for coverage and
# builds it with ASan and UBSan.
foreach(target vdb_render scene_file cli_options)
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  target_link_libraries(fuzz_${target} PRIVATE zeta_cli)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
