# The fuzz harnesses, built two ways:
# - ZETA_FUZZ=ON (tools/fuzz.sh; clang-14 with libclang-rt-14-dev): fuzz_TARGET, linked with
#   libFuzzer, every target instrumented for coverage and built with ASan and UBSan.
# - with the tests: fuzz_replay_TARGET, linked with replay_main.cpp, and ctest replays each
#   harness on its findings (fuzz/findings/TARGET/, every crash or hang a fuzzer found) and
#   its seeds.
set(ZETA_FUZZ_TARGETS vdb_render scene_file cli_options)

if(ZETA_FUZZ)
  foreach(target ${ZETA_FUZZ_TARGETS})
    add_executable(fuzz_${target} ${target}_fuzzer.cpp)
    target_link_libraries(fuzz_${target} PRIVATE zeta_cli zeta_internal)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(NOT BUILD_TESTING)
  return()
endif()
# The seeds tools/fuzz.sh starts each corpus from (those inside the repository).
file(GLOB seeds_vdb_render "${PROJECT_SOURCE_DIR}/assets/*.vdb")
file(GLOB seeds_scene_file "${PROJECT_SOURCE_DIR}/assets/scenes/*.json" "${CMAKE_CURRENT_SOURCE_DIR}/seeds/scene_file/*")
file(GLOB seeds_cli_options "${CMAKE_CURRENT_SOURCE_DIR}/seeds/cli_options/*")
foreach(target ${ZETA_FUZZ_TARGETS})
  add_executable(fuzz_replay_${target} ${target}_fuzzer.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE zeta_cli zeta_internal)
  target_compile_definitions(fuzz_replay_${target} PRIVATE ZETA_TIME_SCALE=${ZETA_TIME_SCALE})
  file(GLOB findings CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/findings/${target}/*")
  add_test(NAME FuzzReplay.${target} COMMAND fuzz_replay_${target} ${findings} ${seeds_${target}})
  math(EXPR timeout "300 * ${ZETA_TIME_SCALE}")
  set_tests_properties(FuzzReplay.${target} PROPERTIES TIMEOUT ${timeout})
endforeach()
