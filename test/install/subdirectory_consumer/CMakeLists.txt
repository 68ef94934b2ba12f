# An ECU project that vendors ehctl with add_subdirectory: it must get the interface
# target ehctl::ehctl and nothing else (no other target, no install rule).
cmake_minimum_required(VERSION 3.16)
project(ehctl_subdirectory_consumer LANGUAGES CXX)

if(NOT DEFINED EHCTL_SOURCE_DIR)
  message(FATAL_ERROR "-DEHCTL_SOURCE_DIR=<ehctl checkout> is required")
endif()
add_subdirectory(${EHCTL_SOURCE_DIR} ehctl)

get_property(ehctl_targets DIRECTORY ${EHCTL_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
get_property(ehctl_subdirs DIRECTORY ${EHCTL_SOURCE_DIR} PROPERTY SUBDIRECTORIES)
if(NOT ehctl_targets STREQUAL "ehctl" OR ehctl_subdirs)
  message(FATAL_ERROR "add_subdirectory(ehctl) defined targets [${ehctl_targets}] and "
                      "subdirectories [${ehctl_subdirs}]; expected only the target ehctl")
endif()

add_executable(ehctl_consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/main.cpp)
target_link_libraries(ehctl_consumer PRIVATE ehctl::ehctl)
