cmake_minimum_required(VERSION 3.16)
project(ehctl VERSION 0.1.0 DESCRIPTION "Friction-compensated control of electro-hydraulic actuators"
        LANGUAGES CXX)

# Tests, tools and benchmarks default ON only when ehctl is the top-level project, so
# that add_subdirectory(ehctl) in an ECU project builds nothing but the library.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(EHCTL_TOP_LEVEL ON)
else()
  set(EHCTL_TOP_LEVEL OFF)
endif()
option(EHCTL_BUILD_TESTS "Build the GoogleTest suites" ${EHCTL_TOP_LEVEL})
option(EHCTL_BUILD_TOOLS "Build the ehctl command-line tool" ${EHCTL_TOP_LEVEL})
option(EHCTL_BUILD_BRIDGE "Build the LCM HIL bridge" ${EHCTL_TOP_LEVEL})
option(EHCTL_BUILD_BENCH "Build the Google Benchmark programs" ${EHCTL_TOP_LEVEL})
option(EHCTL_BUILD_EXAMPLES "Build the examples" ${EHCTL_TOP_LEVEL})
option(EHCTL_INSTALL "Generate ehctl's install rules and CMake package" ${EHCTL_TOP_LEVEL})

option(EHCTL_BUILD_FUZZ "Build the libFuzzer harnesses of test/fuzz (needs clang)" OFF)
set(EHCTL_SANITIZE "" CACHE STRING
    "Sanitizers for everything ehctl builds, e.g. address,undefined (empty: none)")

if(EHCTL_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A parent project may bring its own Eigen target.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

# Before the target: its INSTALL_INTERFACE uses CMAKE_INSTALL_INCLUDEDIR.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/ForbidLinks.cmake)

# ---- the header-only library -------------------------------------------------
add_library(ehctl INTERFACE)
add_library(ehctl::ehctl ALIAS ehctl)
# ehctl/version.hpp is generated from project(VERSION): the version is written once.
set(EHCTL_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${EHCTL_GENERATED_INCLUDE_DIR}/ehctl/version.hpp @ONLY)
target_include_directories(ehctl INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${EHCTL_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ehctl INTERFACE cxx_std_17)
target_link_libraries(ehctl INTERFACE Eigen3::Eigen)

if(EHCTL_INSTALL)
  install(TARGETS ehctl EXPORT ehctlTargets)
  install(DIRECTORY include/ehctl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${EHCTL_GENERATED_INCLUDE_DIR}/ehctl/version.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ehctl)
  install(EXPORT ehctlTargets NAMESPACE ehctl:: DESTINATION ${CMAKE_INSTALL_DATADIR}/ehctl/cmake)
  configure_package_config_file(cmake/ehctlConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ehctlConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/ehctl/cmake)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ehctlConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/ehctlConfig.cmake
          ${PROJECT_BINARY_DIR}/ehctlConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/ehctl/cmake)
endif()

# Sanitizer builds (scripts/run-sanitizers.sh): every report is fatal, so a run with
# no report is a clean run. The fuzz harnesses need the parsers compiled with
# coverage instrumentation; the flags apply to the whole build so nothing is missed.
if(EHCTL_SANITIZE)
  # -g1: line tables, all a symbolised report needs, at a fraction of -g's build cost.
  add_compile_options(-fsanitize=${EHCTL_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${EHCTL_SANITIZE})
endif()
if(EHCTL_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EHCTL_BUILD_FUZZ needs clang (libFuzzer), e.g. CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# No floating-point contraction (a*b + c fused into one rounding) in anything ehctl
# compiles: the Cortex-M4F image (cmake/toolchains/arm-none-eabi-cortex-m4f.cmake) is
# built the same way, so its float controller equals the host's bit for bit, also on a
# host compiled for a CPU with FMA.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-ffp-contract=off)
endif()

# Warnings for everything ehctl itself compiles.
set(EHCTL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# Unity builds: the host libraries and the test binaries compile their sources in
# batches (one generated file including several), so the Eigen, GoogleTest and JSON
# headers are parsed, and each template instantiated, once per batch instead of once
# per file. This is most of a cold build's CPU (CI has no compiler cache). Off rebuilds
# one file at a time, quicker while editing a single test.
option(EHCTL_UNITY_BUILD "Compile ehctl's host libraries and test binaries in unity batches" ON)
function(ehctl_unity_build target batch_size)
  if(EHCTL_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch_size})
  endif()
endfunction()

if(EHCTL_BUILD_TOOLS)
  add_subdirectory(src)
endif()
if(EHCTL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(EHCTL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(EHCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
# After the tests block (enable_testing) and the tool (ehctl_cli_core).
if(EHCTL_BUILD_BRIDGE)
  add_subdirectory(bridge)
endif()
# After the bridge: the LCM decoder harnesses link its generated types.
if(EHCTL_BUILD_FUZZ)
  add_subdirectory(test/fuzz)
endif()
