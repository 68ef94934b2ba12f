# Google Benchmark programs. Performance is measured here, never in the test suites;
# the programs are built by every build (so they keep compiling) and run by hand:
#   build/bench/friction_bench, build/bench/fuzzy_bench, build/bench/ehb_bench,
#   build/bench/ehs_bench (bench/plant_tick.sh: their plant-tick medians)
find_package(benchmark REQUIRED)

add_executable(friction_bench friction_bench.cpp)
target_link_libraries(friction_bench PRIVATE ehctl::ehctl benchmark::benchmark)
target_compile_options(friction_bench PRIVATE ${EHCTL_WARNINGS})

add_executable(fuzzy_bench fuzzy_bench.cpp)
target_link_libraries(fuzzy_bench PRIVATE ehctl::ehctl benchmark::benchmark)
target_compile_options(fuzzy_bench PRIVATE ${EHCTL_WARNINGS})

add_executable(ehb_bench ehb_bench.cpp)
target_link_libraries(ehb_bench PRIVATE ehctl::ehctl benchmark::benchmark)
target_compile_options(ehb_bench PRIVATE ${EHCTL_WARNINGS})

add_executable(ehs_bench ehs_bench.cpp)
target_link_libraries(ehs_bench PRIVATE ehctl::ehctl benchmark::benchmark)
target_compile_options(ehs_bench PRIVATE ${EHCTL_WARNINGS})

# Raw-LCM ping-pong with the bridge's message sizes: the floor under `ehctl hil
# --mode realtime`'s round trip (run inside a network namespace: bench/hil_vs_floor.sh).
find_library(EHCTL_LCM_LIBRARY lcm)
if(EHCTL_LCM_LIBRARY)
  add_executable(lcm_pingpong lcm_pingpong.cpp)
  target_link_libraries(lcm_pingpong PRIVATE ${EHCTL_LCM_LIBRARY})
  target_compile_options(lcm_pingpong PRIVATE ${EHCTL_WARNINGS})
endif()
