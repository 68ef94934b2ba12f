# libFuzzer harnesses (EHCTL_BUILD_FUZZ=ON, clang): one executable per input parser.
# scripts/fuzz.sh runs each for a time budget on its seed corpus (corpus/<name>/).
foreach(harness fuzz_csv fuzz_fis fuzz_params)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE ehctl_cli_core)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()

if(TARGET ehctl_bridge_core)
  foreach(node plant controller)
    add_executable(fuzz_lcm_${node} fuzz_lcm_decode.cpp)
    target_link_libraries(fuzz_lcm_${node} PRIVATE ehctl_bridge_core)
    target_link_options(fuzz_lcm_${node} PRIVATE -fsanitize=fuzzer)
  endforeach()
  target_compile_definitions(fuzz_lcm_plant PRIVATE EHCTL_FUZZ_NODE=ehctl::fuzz::PlantNodeMessages)
  target_compile_definitions(fuzz_lcm_controller PRIVATE
                             EHCTL_FUZZ_NODE=ehctl::fuzz::ControllerNodeMessages)
endif()
