# Packaging acceptance: install this build tree into a fresh prefix, then configure,
# build and run an outside project that only knows find_package(ehctl CONFIG).
# The driver is a CMake script (install_consumer.cmake) so it runs wherever cmake does.

set(_ehctl_install_work ${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work)

add_test(NAME ehctl_install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DEHCTL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DEHCTL_VERSION=${PROJECT_VERSION}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${_ehctl_install_work}
    -DCONFIG=$<CONFIG>
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DGENERATOR_PLATFORM=${CMAKE_GENERATOR_PLATFORM}"
    "-DGENERATOR_TOOLSET=${CMAKE_GENERATOR_TOOLSET}"
    "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DEIGEN3_DIR=${Eigen3_DIR}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
# It configures and compiles a project of its own: run it alone, with time to spare.
set_tests_properties(ehctl_install_consumer PROPERTIES
  TIMEOUT 600
  LABELS "packaging"
  RUN_SERIAL TRUE)

# Vendoring: add_subdirectory(ehctl) gives the interface target and nothing else.
add_test(NAME ehctl_subdirectory_consumer
  COMMAND ${CMAKE_COMMAND}
    -DEHCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/subdirectory_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory_consumer_work
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DEIGEN3_DIR=${Eigen3_DIR}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/subdirectory_consumer.cmake)
set_tests_properties(ehctl_subdirectory_consumer PROPERTIES
  TIMEOUT 600
  LABELS "packaging"
  RUN_SERIAL TRUE)
