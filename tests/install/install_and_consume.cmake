# Installs the built tree into a fresh prefix, configures and builds examples/cpp_pipeline
# against it with find_package(zeta CONFIG REQUIRED), runs it, and runs the installed zeta
# executable and Python module. Arguments: -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= [-DPYTHON=]
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/zeta/zeta.h include/zeta/version.h include/zeta/render_job.h bin/zeta libexec/zeta/zeta-cli
          lib/cmake/zeta/zetaConfig.cmake lib/cmake/zeta/zetaTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# The public API only: include/zeta/*.h, no folder below it and nothing beside it.
file(GLOB_RECURSE installed_headers RELATIVE ${prefix}/include ${prefix}/include/*)
foreach(h ${installed_headers})
  if(NOT h MATCHES "^zeta/[a-z_]+\\.h$")
    message(FATAL_ERROR "installed beside the public API: include/${h}")
  endif()
endforeach()
run("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp_pipeline -B ${WORK_DIR}/consumer
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run("run the consumer" ${WORK_DIR}/consumer/pipeline ${WORK_DIR}/pipeline.exr)
if(NOT last_output MATCHES "progress 100%" OR NOT last_output MATCHES "cancelled\n")
  message(FATAL_ERROR "the consumer did not report progress and a cancel")
endif()
if(NOT EXISTS ${WORK_DIR}/pipeline.exr)
  message(FATAL_ERROR "the consumer wrote no image")
endif()
run("the installed zeta" ${prefix}/bin/zeta --version)
if(PYTHON)
  file(GLOB module ${prefix}/lib/python3/dist-packages/zeta*.so)
  if(NOT module)
    message(FATAL_ERROR "the Python module was not installed")
  endif()
  run("the installed Python module" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/lib/python3/dist-packages
      ${PYTHON} -c "import zeta; print('zeta', zeta.__version__, zeta.__file__)")
endif()
