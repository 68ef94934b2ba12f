# Small programs showing library use in an ECU-style task. Built with the embedded
# flags (no exceptions, no RTTI, Eigen forbidden to allocate), as an ECU build would.
add_executable(friction_compensation_task friction_compensation_task.cpp)
target_link_libraries(friction_compensation_task PRIVATE ehctl::ehctl)
target_compile_options(friction_compensation_task PRIVATE -fno-exceptions -fno-rtti
  ${EHCTL_WARNINGS})
target_compile_definitions(friction_compensation_task PRIVATE EIGEN_NO_MALLOC)

# The Cortex-M4F ECU images (examples/ecu_m4f, a project of its own on the cross
# toolchain), built with the host tool's calibration whenever arm-none-eabi-gcc is
# installed: <build>/ecu_m4f/ehb_smc.elf and ehs_fuzzy.elf.
find_program(EHCTL_ARM_GCC arm-none-eabi-gcc)
if(EHCTL_ARM_GCC AND TARGET ehctl_cli)
  include(ExternalProject)
  ExternalProject_Add(ecu_m4f_images
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ecu_m4f
    BINARY_DIR ${CMAKE_BINARY_DIR}/ecu_m4f
    CMAKE_GENERATOR Ninja
    CMAKE_ARGS
      -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake
      -DEHCTL_TOOL=$<TARGET_FILE:ehctl_cli>
    DEPENDS ehctl_cli
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
else()
  message(STATUS "ehctl ECU images: skipped (no arm-none-eabi-gcc; scripts/install-deps.sh installs it)")
endif()
