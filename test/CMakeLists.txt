find_package(GTest REQUIRED)
include(GoogleTest)

# One binary for the library suites; folders mirror include/ehctl/. New *_test.cpp
# files are picked up by the glob (re-run cmake after adding one).
file(GLOB EHCTL_LIBRARY_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/can/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/friction/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/identification/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/estimation/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/control/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plant/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reference/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vehicle/*_test.cpp)
add_executable(ehctl_tests ${EHCTL_LIBRARY_TESTS} support/malloc_counter.cpp
               support/eigen_assert_hook.cpp)
target_include_directories(ehctl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(ehctl_tests PRIVATE ehctl::ehctl GTest::gtest GTest::gtest_main)
target_compile_options(ehctl_tests PRIVATE ${EHCTL_WARNINGS})
# Eigen's assertions stay on in the Release tests and report to gtest; with
# EIGEN_RUNTIME_NO_MALLOC an Eigen heap allocation inside ForbidEigenHeap is one.
target_compile_definitions(ehctl_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(ehctl_tests PRIVATE
  "SHELL:-include ${CMAKE_CURRENT_SOURCE_DIR}/support/eigen_assert_hook.hpp")

# The embedded build: the core for float without exceptions or RTTI, as on an ECU, so
# a header that throws, uses typeid or needs double fails to compile.
add_library(ehctl_embedded_float STATIC embedded/embedded_float.cpp)
target_link_libraries(ehctl_embedded_float PRIVATE ehctl::ehctl)
target_compile_options(ehctl_embedded_float PRIVATE -fno-exceptions -fno-rtti ${EHCTL_WARNINGS}
                       -Werror)
ehctl_unity_build(ehctl_tests 8)
# It replaces the global allocation functions: alone, away from the headers that declare them.
set_source_files_properties(support/malloc_counter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
gtest_discover_tests(ehctl_tests DISCOVERY_TIMEOUT 60)

if(TARGET ehctl_cli_core)
  add_subdirectory(ecu)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/install/CMakeLists.txt)
  add_subdirectory(install)
endif()
