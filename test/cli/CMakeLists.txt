# The command-line tests are pytest suites (test_*.py), run outside CTest:
#   EHCTL_BIN=<build>/src/ehctl python3 -m pytest test/cli
# The C++ tests of the tool's own code (the parameter schema) are built here and run
# by CTest.
if(TARGET ehctl_cli_core)
  add_executable(ehctl_cli_tests param_fields_test.cpp seed_statistics_test.cpp ps_curve_test.cpp
                 ehs_relay_test_test.cpp ehs_hold_ripple_test.cpp)
  target_link_libraries(ehctl_cli_tests PRIVATE ehctl_cli_core GTest::gtest GTest::gtest_main)
  target_compile_options(ehctl_cli_tests PRIVATE ${EHCTL_WARNINGS})
  ehctl_unity_build(ehctl_cli_tests 4)
  gtest_discover_tests(ehctl_cli_tests DISCOVERY_TIMEOUT 60)
endif()
