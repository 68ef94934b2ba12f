# cmake -P driver for the ehctl_subdirectory_consumer test (see CMakeLists.txt here):
# configure, build and run a project that add_subdirectory()s this checkout, then
# install it into an empty prefix and require that nothing was installed.
# Inputs (-D): EHCTL_SOURCE_DIR, CONSUMER_SOURCE_DIR, WORK_DIR, GENERATOR, MAKE_PROGRAM,
# CXX_COMPILER, EIGEN3_DIR.
cmake_minimum_required(VERSION 3.16)

set(build ${WORK_DIR}/build)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${prefix})

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "[${name}] failed (${rc}): ${cmd}\n--- stdout ---\n${out}\n--- stderr ---\n${err}")
  endif()
  message(STATUS "[${name}] ok")
endfunction()

set(extra)
if(NOT "${MAKE_PROGRAM}" STREQUAL "")
  list(APPEND extra "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(NOT "${EIGEN3_DIR}" STREQUAL "")
  list(APPEND extra "-DEigen3_DIR=${EIGEN3_DIR}")
endif()
run_step(configure ${CMAKE_COMMAND} -G "${GENERATOR}" -S ${CONSUMER_SOURCE_DIR} -B ${build}
  "-DEHCTL_SOURCE_DIR=${EHCTL_SOURCE_DIR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  -DCMAKE_BUILD_TYPE=Release ${extra})
run_step(build ${CMAKE_COMMAND} --build ${build})
run_step(run ${build}/ehctl_consumer)
run_step(install ${CMAKE_COMMAND} --install ${build} --prefix ${prefix})
file(GLOB_RECURSE installed ${prefix}/*)
if(installed)
  message(FATAL_ERROR "[install] add_subdirectory(ehctl) installed files: ${installed}")
endif()
message(STATUS "[install] ok: nothing installed")
