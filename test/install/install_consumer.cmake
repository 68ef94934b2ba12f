# cmake -P driver for the ehctl_install_consumer test (see CMakeLists.txt here).
#
# Inputs (-D): EHCTL_BUILD_DIR, EHCTL_VERSION, CONSUMER_SOURCE_DIR, WORK_DIR, CONFIG,
# GENERATOR, GENERATOR_PLATFORM, GENERATOR_TOOLSET, MAKE_PROGRAM, CXX_COMPILER, EIGEN3_DIR.
#
# Steps, each failing the test with its output on error:
#   1. cmake --install EHCTL_BUILD_DIR --prefix WORK_DIR/prefix
#   2. check the installed package files are where find_package looks
#   3. configure the consumer against that prefix only, with the same generator/compiler
#   4. build it, 5. run it.
cmake_minimum_required(VERSION 3.16)

foreach(var EHCTL_BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run_step name)
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "[${name}] failed (${rc}): ${cmd}\n--- stdout ---\n${out}\n--- stderr ---\n${err}")
  endif()
  message(STATUS "[${name}] ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# 1. install
set(config_args)
if(NOT "${CONFIG}" STREQUAL "")
  set(config_args --config ${CONFIG})
endif()
run_step(install ${CMAKE_COMMAND} --install ${EHCTL_BUILD_DIR} --prefix ${prefix} ${config_args})

# 2. the package must be complete on disk, not just "install succeeded"
file(GLOB_RECURSE config_files ${prefix}/*/ehctlConfig.cmake)
file(GLOB_RECURSE header ${prefix}/*/ehctl/friction/lugre.hpp)
if(NOT config_files)
  message(FATAL_ERROR "[layout] no ehctlConfig.cmake under ${prefix}")
endif()
if(NOT header)
  message(FATAL_ERROR "[layout] ehctl/friction/lugre.hpp not installed under ${prefix}")
endif()
message(STATUS "[layout] ok: ${config_files}")

# 3. configure: only the temporary prefix (plus Eigen's own location) is searchable
set(gen_args -G "${GENERATOR}")
if(NOT "${GENERATOR_PLATFORM}" STREQUAL "")
  list(APPEND gen_args -A "${GENERATOR_PLATFORM}")
endif()
if(NOT "${GENERATOR_TOOLSET}" STREQUAL "")
  list(APPEND gen_args -T "${GENERATOR_TOOLSET}")
endif()
if(NOT "${MAKE_PROGRAM}" STREQUAL "")
  list(APPEND gen_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
set(type_args)
if(NOT "${CONFIG}" STREQUAL "")
  set(type_args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
set(eigen_args)
if(NOT "${EIGEN3_DIR}" STREQUAL "")
  set(eigen_args "-DEigen3_DIR=${EIGEN3_DIR}")
endif()
run_step(configure ${CMAKE_COMMAND} ${gen_args}
  -S ${CONSUMER_SOURCE_DIR} -B ${consumer_build}
  "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  "-DEHCTL_EXPECTED_PREFIX=${prefix}"
  "-DEHCTL_EXPECTED_VERSION=${EHCTL_VERSION}"
  ${type_args} ${eigen_args})

# 4. build
run_step(build ${CMAKE_COMMAND} --build ${consumer_build} ${config_args})

# 5. run (single- and multi-config generators put the binary in different places)
find_program(consumer_exe NAMES ehctl_consumer
  PATHS ${consumer_build} ${consumer_build}/${CONFIG} NO_DEFAULT_PATH)
if(NOT consumer_exe)
  message(FATAL_ERROR "[run] ehctl_consumer not found in ${consumer_build}")
endif()
run_step(run ${consumer_exe})
message(STATUS "[run] output:\n${step_output}")
