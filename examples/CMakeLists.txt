# Small programs showing library use in an ECU-style task. Built with the embedded
# flags (no exceptions, no RTTI, Eigen forbidden to allocate), as an ECU build would.
add_executable(friction_compensation_task friction_compensation_task.cpp)
target_link_libraries(friction_compensation_task PRIVATE ehctl::ehctl)
target_compile_options(friction_compensation_task PRIVATE -fno-exceptions -fno-rtti
  ${EHCTL_WARNINGS})
target_compile_definitions(friction_compensation_task PRIVATE EIGEN_NO_MALLOC)
