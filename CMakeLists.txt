cmake_minimum_required(VERSION 3.25)
project(vantage VERSION 0.1.0 LANGUAGES CXX)

option(VANTAGE_BUILD_SERVER "Build the gRPC planner service" ON)
option(VANTAGE_BUILD_CLIENT "Build the sample clients" ON)
option(VANTAGE_BUILD_TESTS "Build the tests" ON)
option(VANTAGE_BUILD_BENCH "Build the benchmarks" ON)
option(VANTAGE_WERROR "Treat warnings as errors" OFF)
option(VANTAGE_AVX512_WALK "Build the AVX-512 ray walk (x86-64 only; chosen at run time)" ON)
set(VANTAGE_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")
option(VANTAGE_FUZZ "Build only the libFuzzer harnesses (clang; scripts/fuzz)" OFF)
option(VANTAGE_BUILD_ROS "Build the ROS 1 bridge (client/ros/) when Debian's ROS packages are found"
       ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(VantageCompilerOptions)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap 1.9 REQUIRED)
find_package(dynamicEDT3D 1.9 REQUIRED)
# Paths to views. OMPL 1.5 has no CMake target: its include directories and libraries.
find_package(ompl 1.5 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
# Arms: URDF parsing (urdfdom, kdl_parser) and kinematics (KDL), linked by path (kdl_parser's
# pkg-config file and CMake config pull in what Debian does not ship; see docs of robots.h).
find_path(KDL_INCLUDE_DIR kdl/chain.hpp REQUIRED)
find_library(KDL_LIBRARY orocos-kdl REQUIRED)
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_library(URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
# An arm's links against the maps: FCL (with its OctoMap type), the URDF's meshes read with Assimp;
# linked by path, as KDL is, so that the installed static library needs no CMake packages of them.
find_library(FCL_LIBRARY fcl REQUIRED)
find_library(ASSIMP_LIBRARY assimp REQUIRED)
# Set-cover selection: GLPK's branch and bound, linked by path as well.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

add_subdirectory(core)

if(VANTAGE_BUILD_CLIENT OR VANTAGE_BUILD_BENCH)
  find_package(assimp 5 REQUIRED)
  find_package(embree 3 REQUIRED)
  add_subdirectory(sim)
endif()

if(VANTAGE_BUILD_SERVER OR VANTAGE_BUILD_CLIENT)
  find_package(Protobuf 3.21 REQUIRED)
  find_package(gRPC 1.51 CONFIG REQUIRED)
  find_package(yaml-cpp REQUIRED)
  add_subdirectory(proto)
  add_subdirectory(wire)
endif()
if(VANTAGE_BUILD_SERVER)
  find_package(ZLIB REQUIRED)
  find_package(OpenSSL REQUIRED)  # SHA-256 and constant-time comparison of tokens
  find_library(ZSTD_LIBRARY zstd REQUIRED)
  add_library(zstd UNKNOWN IMPORTED)
  set_target_properties(zstd PROPERTIES IMPORTED_LOCATION ${ZSTD_LIBRARY})
  add_subdirectory(server)
endif()
if(VANTAGE_BUILD_CLIENT)
  add_subdirectory(client)
endif()

if(VANTAGE_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(VANTAGE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# The bench measures the server (its streams) and vantage-sim's loop too.
if(VANTAGE_BUILD_BENCH AND VANTAGE_BUILD_SERVER AND VANTAGE_BUILD_CLIENT)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
