# An outside project using an installed ehctl: nothing from the source tree.
cmake_minimum_required(VERSION 3.16)
project(ehctl_consumer LANGUAGES CXX)

find_package(ehctl CONFIG REQUIRED)

# When driven by the install test, prove the package came from the temporary prefix
# and has the version of the tree that was installed.
if(DEFINED EHCTL_EXPECTED_PREFIX)
  get_filename_component(found_dir "${ehctl_DIR}" REALPATH)
  get_filename_component(expected_dir "${EHCTL_EXPECTED_PREFIX}" REALPATH)
  string(FIND "${found_dir}" "${expected_dir}/" pos)
  if(NOT pos EQUAL 0)
    message(FATAL_ERROR "ehctl found at ${ehctl_DIR}, not under ${EHCTL_EXPECTED_PREFIX}")
  endif()
endif()
if(DEFINED EHCTL_EXPECTED_VERSION AND NOT ehctl_VERSION VERSION_EQUAL EHCTL_EXPECTED_VERSION)
  message(FATAL_ERROR "ehctl_VERSION ${ehctl_VERSION} != ${EHCTL_EXPECTED_VERSION}")
endif()
if(NOT TARGET ehctl::ehctl)
  message(FATAL_ERROR "find_package(ehctl) did not define ehctl::ehctl")
endif()

add_executable(ehctl_consumer main.cpp)
target_link_libraries(ehctl_consumer PRIVATE ehctl::ehctl)
