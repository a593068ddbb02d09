# The library holds all rendering code; the CLI is a thin client of its API (zeta/zeta.h).
# Sources by concept, in the order data flows (docs/architecture.md): .vdb -> grid -> span ->
# sample -> zeta/g -> pixel -> file.
add_library(zeta_lib SHARED
  vdb/density_volume.cpp
  vdb/file_read_buffer.cpp
  vdb/grid_catalog.cpp
  vdb/vec3_grid.cpp
  vdb/grid_handover.cpp
  vdb/sandboxed_read.cpp
  vdb/voxel_validation.cpp
  vdb/span_topology.cpp
  vdb/dense_grid.cpp
  vdb/leaf_bricks.cpp
  vdb/leaf_occupancy.cpp
  vdb/majorant_grid.cpp
  vdb/light_columns.cpp
  vdb/vdb_file.cpp
  generate/fractal_cloud.cpp
  generate/cloud_velocity.cpp
  integrate/optical_table.cpp
  simd/simd_level.cpp
  simd/kernels_avx2.cpp
  simd/kernels_avx512.cpp
  scene/blackbody.cpp
  scene/transfer_function.cpp
  scene/json_reader.cpp
  scene/scene_file.cpp
  render/camera.cpp
  render/deep_pixel.cpp
  render/volume_scene.cpp
  render/velocity_field.cpp
  render/settings_fit.cpp
  render/pixel_loop.cpp
  render/kernel.cpp
  render/kernels_emission_absorption.cpp
  render/kernels_single_scattering.cpp
  render/kernels_transfer_function.cpp
  render/path_setup.cpp
  render/path_kernels_absorbing.cpp
  render/path_kernels_scattering.cpp
  render/shadow_cache.cpp
  render/shadow_map.cpp
  render/settings_validation.cpp
  render/renderer.cpp
  render/render_budget.cpp
  vdb_render/vdb_render_camera.cpp
  vdb_render/vdb_render_model.cpp
  vdb_render/vdb_render_settings.cpp
  accuracy/reference.cpp
  accuracy/error_estimate.cpp
  accuracy/accuracy_study.cpp
  accuracy/path_study.cpp
  image/image_io.cpp
  image/deep_compositing.cpp
  image/deep_image_io.cpp
  image/exr_attributes.cpp
  image/image_difference.cpp
  image/image_parts.cpp
  image/atomic_file.cpp
  api/options.cpp
  api/render_job.cpp
  api/frame_sequence.cpp
)
# The kernels are the library's largest files: each compiles on its own, in parallel.
set_source_files_properties(render/kernels_emission_absorption.cpp render/kernels_single_scattering.cpp
                            render/kernels_transfer_function.cpp render/path_kernels_absorbing.cpp
                            render/path_kernels_scattering.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The SIMD kernels, each for its instruction set (simd_level.cpp dispatches at run time, so the
# library itself stays baseline x86-64). Alone in their units, without the precompiled headers
# (built for the baseline) or unity batches (which would spread the flags to other files).
# Why -ffp-contract=off: a multiply and add the scalar code rounds twice (the baseline has no
# FMA) must round twice here too, so that positions and depths agree bit for bit.
set_source_files_properties(simd/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off;-Wno-maybe-uninitialized;-Wno-uninitialized")
set_source_files_properties(simd/kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mavx512f;-mavx512vl;-mavx512dq;-ffp-contract=off;-Wno-maybe-uninitialized;-Wno-uninitialized")
set_source_files_properties(simd/kernels_avx2.cpp simd/kernels_avx512.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON)
# The version header, generated from project(); installed beside zeta.h.
configure_file(${PROJECT_SOURCE_DIR}/include/zeta/version.h.in ${PROJECT_BINARY_DIR}/generated/zeta/version.h @ONLY)
# The public API is include/zeta/*.h alone (<zeta/zeta.h>); src/ is the library's own. The CLI
# and the Python module see only the public headers; the tests, fuzzers and benchmarks link
# zeta_internal for the internals they test.
target_include_directories(zeta_lib
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(zeta_lib PRIVATE -Wall -Wextra)
target_link_libraries(zeta_lib PUBLIC
  OpenVDB::openvdb TBB::tbb OpenEXR::OpenEXR Imath::Imath PNG::PNG nlohmann_json::nlohmann_json)
set_target_properties(zeta_lib PROPERTIES OUTPUT_NAME zeta EXPORT_NAME zeta VERSION ${PROJECT_VERSION}
                                          SOVERSION ${PROJECT_VERSION_MAJOR})
# OpenVDB's and TBB's headers take most of a translation unit's parse: compiled once per target.
zeta_precompile(zeta_lib)
# Why -Bsymbolic-functions: the library's calls to its own functions (and its vtables' slots)
# bind when it is linked, not by the dynamic loader's symbol lookups at every start; data
# (OpenVDB's template statics) still resolves to one copy. Measured on `zeta --version`.
target_link_options(zeta_lib PRIVATE -Wl,-Bsymbolic-functions)

add_library(zeta_internal INTERFACE)
target_include_directories(zeta_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zeta_internal INTERFACE zeta_lib)

# The command-line front end: option parsing and the subcommands, a static library so the
# tests can call its parsers; main.cpp only dispatches.
add_library(zeta_cli STATIC
  cli/option_parsing.cpp
  cli/parse_errors.cpp
  cli/scene_options.cpp
  cli/render_command.cpp
  cli/stats_report.cpp
  cli/info_command.cpp
  cli/diff_command.cpp
  cli/study_command.cpp
  cli/cloud_command.cpp
  cli/convert_command.cpp
  cli/merge_command.cpp
  cli/output_options.cpp
  cli/flatten_command.cpp
  cli/interrupts.cpp
  cli/progress_bar.cpp
  cli/vdb_render_options.cpp
)
target_compile_options(zeta_cli PRIVATE -Wall -Wextra)
# Its own headers (cli/...); it includes nothing else of src/ but the public API (the
# Layering test holds it to that).
target_include_directories(zeta_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zeta_cli PUBLIC zeta_lib CLI11::CLI11)
zeta_precompile(zeta_cli)
# zeta study draws its plot with tools/plot_study.py from this source tree.
target_compile_definitions(zeta_cli PRIVATE ZETA_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")

# The command line proper, in libexec/zeta/ (in the build tree and where installed), run by
# the zeta launcher (cli/launcher.cpp), which links only libc and sets glibc's tunables first.
add_executable(zeta_main cli/main.cpp)
target_compile_options(zeta_main PRIVATE -Wall -Wextra)
target_link_libraries(zeta_main PRIVATE zeta_cli)
set_target_properties(zeta_main PROPERTIES OUTPUT_NAME zeta-cli RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/libexec/zeta
                                           INSTALL_RPATH "$ORIGIN/../../${CMAKE_INSTALL_LIBDIR}")
add_executable(zeta cli/launcher.cpp)
target_compile_options(zeta PRIVATE -Wall -Wextra)
# libstdc++ and libgcc linked in, libm dropped: the launcher's process loads libc alone.
target_link_options(zeta PRIVATE -static-libstdc++ -static-libgcc -Wl,--as-needed)
set_target_properties(zeta PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Building zeta builds what it runs.
add_dependencies(zeta zeta_main)

# cmake --install: the library, its headers, the zeta executable and a CMake package, so
# find_package(zeta CONFIG REQUIRED) + target_link_libraries(app zeta::zeta) works.
install(TARGETS zeta_lib EXPORT zetaTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS zeta RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS zeta_main RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/zeta)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/zeta DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/generated/zeta/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/zeta)
install(EXPORT zetaTargets NAMESPACE zeta:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/zeta)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/zetaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/zetaConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/zeta)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/zetaConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/zetaConfig.cmake ${PROJECT_BINARY_DIR}/zetaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/zeta)
