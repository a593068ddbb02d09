include(GoogleTest)
math(EXPR zeta_test_timeout "300 * ${ZETA_TIME_SCALE}")

# The tests TSan runs (tools/test.sh --sanitize thread runs ctest -R on the threaded ones):
# a TSan build compiles only these files, the others' tests never run there.
set(zeta_threaded_library_tests
  vdb/leaf_bricks_test.cpp
  render/determinism_test.cpp
  render/effects_test.cpp
  render/shadow_map_test.cpp
  vdb_render/vdb_render_parity_test.cpp
  image/image_parts_test.cpp
  api/render_api_test.cpp
  api/frame_sequence_test.cpp
)
# The longest first (ctest starts them in this order): the kill-and-resume sequence, the
# corruption sweep, the farm recipes.
set(zeta_threaded_cli_tests
  cli/interrupt_cli_test.cpp
  cli/pipeline_cli_test.cpp
  cli/scene_cli_test.cpp
)
if(ZETA_SANITIZE STREQUAL "thread")
  set(zeta_library_tests ${zeta_threaded_library_tests})
  set(zeta_cli_tests ${zeta_threaded_cli_tests})
else()
  set(zeta_library_tests
    core/convention_test.cpp
    vdb/span_walker_test.cpp
    vdb/leaf_bricks_test.cpp
    vdb/leaf_occupancy_test.cpp
    vdb/block_dda_test.cpp
    vdb/light_columns_test.cpp
    vdb/file_read_buffer_test.cpp
    vdb/voxel_validation_test.cpp
    vdb/density_volume_test.cpp
    vdb/sandboxed_read_test.cpp
    vdb/grid_handover_test.cpp
    vdb/grid_catalog_test.cpp
    vdb/span_topology_test.cpp
    integrate/optical_table_test.cpp
    integrate/ray_march_test.cpp
    integrate/depth_march_test.cpp
    simd/brick_run_test.cpp
    integrate/convergence_order_test.cpp
    integrate/slab_reference_test.cpp
    render/analytic_box_test.cpp
    render/hard_cases_test.cpp
    render/sparse_dense_test.cpp
    render/simd_render_test.cpp
    render/determinism_test.cpp
    render/camera_test.cpp
    render/deep_pixel_test.cpp
    render/deep_render_test.cpp
    render/motion_blur_test.cpp
    render/path_tracing_test.cpp
    render/path_majorants_test.cpp
    render/effects_test.cpp
    render/shadow_map_test.cpp
    vdb_render/vdb_render_camera_test.cpp
    vdb_render/vdb_render_parity_test.cpp
    vdb_render/vdb_render_simd_test.cpp
    accuracy/accuracy_study_test.cpp
    accuracy/error_estimate_test.cpp
    accuracy/path_study_test.cpp
    scene/blackbody_test.cpp
    scene/transfer_function_test.cpp
    scene/scene_file_test.cpp
    generate/fractal_cloud_test.cpp
    cli/front_end_test.cpp
    image/image_parts_test.cpp
    image/deep_image_test.cpp
    image/image_io_test.cpp
    render/render_budget_test.cpp
    api/render_api_test.cpp
    api/frame_sequence_test.cpp
  )
  set(zeta_cli_tests
    cli/interrupt_cli_test.cpp
    cli/corruption_cli_test.cpp
    cli/pipeline_cli_test.cpp
    cli/cli_test.cpp
    cli/scene_cli_test.cpp
    cli/convert_cli_test.cpp
    cli/deep_cli_test.cpp
    cli/motion_cli_test.cpp
    cli/path_cli_test.cpp
    cli/fuzz_regression_test.cpp
    cli/front_end_cli_test.cpp
    cli/launcher_cli_test.cpp
  )
endif()

# Test code is compiled at -O1 whatever the build type: it checks the library (built as
# configured), and its own loops are small, while optimizing it fully took much of a build.
# Floating-point results do not depend on the level (no -ffast-math; no FMA contraction on
# baseline x86-64), so the tests check the same numbers.
set(zeta_test_optimization -O1)

# The volumes and settings both test programs build their cases from, compiled once.
add_library(zeta_test_support STATIC support/test_volumes.cpp support/slab_reference.cpp)
target_compile_options(zeta_test_support PRIVATE ${zeta_test_optimization})
target_include_directories(zeta_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zeta_test_support PUBLIC zeta_internal GTest::gtest)

# CLI tests: the real executable, run as a user would, on files written by the test. Defined
# first, so that ctest starts them first: the longest tests (the corruption sweep, the
# kill-and-resume sequence) are theirs, and a fresh clone has no timings to order by.
add_executable(zeta_cli_tests support/cli_runner.cpp ${zeta_cli_tests})
target_compile_options(zeta_cli_tests PRIVATE ${zeta_test_optimization})
target_link_libraries(zeta_cli_tests PRIVATE zeta_test_support GTest::gtest_main)
zeta_precompile(zeta_cli_tests <gtest/gtest.h>)
add_dependencies(zeta_cli_tests zeta)
target_compile_definitions(zeta_cli_tests PRIVATE
  ZETA_TIME_SCALE=${ZETA_TIME_SCALE}
  ZETA_EXE="$<TARGET_FILE:zeta>"
  ZETA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ZETA_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets/real"
  ZETA_REPO_ASSETS="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(zeta_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${zeta_test_timeout})

# Library tests: in-memory volumes, the renderer called directly.
add_executable(zeta_tests ${zeta_library_tests})
target_compile_options(zeta_tests PRIVATE ${zeta_test_optimization})
target_link_libraries(zeta_tests PRIVATE zeta_cli zeta_test_support GTest::gtest_main)
zeta_precompile(zeta_tests <gtest/gtest.h>)
target_compile_definitions(zeta_tests PRIVATE
  ZETA_TIME_SCALE=${ZETA_TIME_SCALE}
  ZETA_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets/real"
  ZETA_REPO_ASSETS="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(zeta_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${zeta_test_timeout})

# The Python module's tests, in pytest under the python3 the module is built for.
if(ZETA_PYTHON_MODULE_DIR)
  add_test(NAME Python.ZetaModule COMMAND ${ZETA_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.ZetaModule PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${ZETA_PYTHON_MODULE_DIR};ZETA_SHARED_ASSETS=${PROJECT_SOURCE_DIR}/../shared/assets/real")
endif()

# cmake --install into a fresh prefix, then a consumer project finds it with find_package.
if(NOT ZETA_SANITIZE)
add_test(NAME Install.ConsumerFindsZetaWithFindPackage
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test -DPYTHON=${ZETA_PYTHON}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.cmake)
set_tests_properties(Install.ConsumerFindsZetaWithFindPackage PROPERTIES TIMEOUT 600)
endif()

# The folders include only the layers below them (tools/check_layers.py, docs/architecture.md).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME Layering.FoldersIncludeOnlyTheLayersBelowThem
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
endif()
