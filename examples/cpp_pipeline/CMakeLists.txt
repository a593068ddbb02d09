# A pipeline tool built against an installed zeta: cmake -DCMAKE_PREFIX_PATH=<zeta's prefix>.
cmake_minimum_required(VERSION 3.22)
project(zeta_pipeline_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(zeta CONFIG REQUIRED)
add_executable(pipeline main.cpp)
target_link_libraries(pipeline PRIVATE zeta::zeta)
