# The Python module `zeta` (pybind11 from Debian's pybind11-dev) for Debian's own python3:
# the one python3-openvdb installs pyopenvdb into (a python3 earlier on the PATH, such as a
# pyenv shim, may not see it). Boost.Python is linked only to take pyopenvdb's grids.
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The python3 the zeta module is built for")
endif()
find_package(pybind11 CONFIG QUIET)
find_package(Boost 1.74 CONFIG QUIET COMPONENTS python${Python_VERSION_MAJOR}${Python_VERSION_MINOR})
if(NOT pybind11_FOUND OR NOT Boost_FOUND)
  message(STATUS "zeta: no Python module (needs pybind11-dev and libboost-python-dev)")
  return()
endif()

pybind11_add_module(zeta_python zeta_module.cpp)
set_target_properties(zeta_python PROPERTIES OUTPUT_NAME zeta LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
                                             INSTALL_RPATH "$ORIGIN/../..")
target_compile_options(zeta_python PRIVATE -Wall -Wextra)
target_link_libraries(zeta_python PRIVATE zeta_lib Boost::python${Python_VERSION_MAJOR}${Python_VERSION_MINOR})
# Debian's layout: PREFIX/lib/python3/dist-packages.
install(TARGETS zeta_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
set(ZETA_PYTHON_MODULE_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
set(ZETA_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)
