# mav: monocular forest flight system (Daftry et al.) as DDS components.
cmake_minimum_required(VERSION 3.25)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

project(mav VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(MAV_BUILD_TESTS "Build the test suite" ON)
option(MAV_BUILD_BENCHMARKS "Build the benchmarks" ON)
# MAV_SANITIZE=address|thread: ASan+UBSan or TSan for everything (turns the benchmarks off).
include(cmake/MavSanitizers.cmake)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video calib3d)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(MAV_SANITIZE STREQUAL "thread")
  include(cmake/MavTsanParallelBackend.cmake)
endif()
if(MAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(MAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Source-tree locations baked into binaries so they find config/ and idl/ when run from build/bin.
set(MAV_SOURCE_DIR ${CMAKE_SOURCE_DIR})
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

include(cmake/MavHelpers.cmake)

add_subdirectory(idl)
add_subdirectory(components)
if(MAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
