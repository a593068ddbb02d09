# Micro-benchmarks (Google Benchmark): not part of `all` or of the tests; tools/bench.sh
# builds and runs them with `cmake --build build --target zeta_micro_bench`.
add_executable(zeta_micro_bench EXCLUDE_FROM_ALL micro_benchmarks.cpp)
target_compile_options(zeta_micro_bench PRIVATE -Wall -Wextra)
target_link_libraries(zeta_micro_bench PRIVATE zeta_internal benchmark::benchmark)
target_compile_definitions(zeta_micro_bench PRIVATE ZETA_REPO_ASSETS="${PROJECT_SOURCE_DIR}/assets")
target_include_directories(zeta_micro_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
