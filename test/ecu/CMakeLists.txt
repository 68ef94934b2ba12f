# The ECU image's host-side pieces: the calibration headers the firmware compiles
# (generated here by the tool, as examples/ecu_m4f generates them) checked against the
# in-process setup, and the PIL link's framing.
set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${gen})
foreach(set ehb ehs)
  add_custom_command(
    OUTPUT ${gen}/${set}_calibration.hpp
    COMMAND ehctl_cli params ${set} --emit-c ${gen}/${set}_calibration.hpp
    DEPENDS ehctl_cli
    COMMENT "ehctl params ${set} --emit-c (host test)"
    VERBATIM)
endforeach()
add_executable(ecu_host_tests calibration_test.cpp pil_link_test.cpp
               ${gen}/ehb_calibration.hpp ${gen}/ehs_calibration.hpp)
target_include_directories(ecu_host_tests PRIVATE ${gen} ${PROJECT_SOURCE_DIR}/examples/ecu_m4f)
target_link_libraries(ecu_host_tests PRIVATE ehctl_cli_core GTest::gtest GTest::gtest_main)
target_compile_options(ecu_host_tests PRIVATE ${EHCTL_WARNINGS})
ehctl_unity_build(ecu_host_tests 2)
gtest_discover_tests(ecu_host_tests DISCOVERY_TIMEOUT 60)

# The images' budgets, no heap/stdio, no double on the per-step path (ELF inspection).
if(TARGET ecu_m4f_images)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME ecu_image_check
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/ecu_m4f/tests/check_image.py
                   ${CMAKE_BINARY_DIR}/ecu_m4f --json ${CMAKE_BINARY_DIR}/ecu_m4f/image_check.json)
endif()
