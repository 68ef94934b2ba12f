# The ehctl command-line tool (host code: heap, exceptions and files allowed).
find_package(CLI11 CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# yaml-cpp 0.7 (Debian 12) exports `yaml-cpp`; 0.8 adds `yaml-cpp::yaml-cpp`.
if(TARGET yaml-cpp::yaml-cpp)
  set(EHCTL_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(EHCTL_YAML_TARGET yaml-cpp)
endif()

# The simulated scenarios (references, plants, controllers, metrics, the rig
# identifications) and the file helpers they use: what the CLI and the HIL bridge
# share. No YAML, JSON or command-line parsing here (checked below).
add_library(ehctl_sim STATIC
  csv.cpp
  input_limits.cpp
  output_file.cpp
  number_format.cpp
  sim/ehb_scenario.cpp
  sim/ehb_mode_scenarios.cpp
  sim/ehb_ps_curve.cpp
  sim/ehb_rig_identification.cpp
  sim/ehs_scenario.cpp
  sim/ehs_identification.cpp
  sim/ehs_rig_identification.cpp
  sim/ehs_hold_ripple.cpp
  sim/ehs_relay_test.cpp
  sim/dcm_scenario.cpp
  sim/seed_statistics.cpp)
target_include_directories(ehctl_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehctl_sim PUBLIC ehctl::ehctl Threads::Threads)
target_compile_options(ehctl_sim PRIVATE ${EHCTL_WARNINGS})
ehctl_unity_build(ehctl_sim 8)
ehctl_forbid_links(ehctl_sim "CLI11|yaml-cpp|nlohmann_json"
                   "the scenarios are shared with the HIL bridge, which parses none of these")

# Everything else but main() in a library, so that the commands and any C++ tests of
# the tool link the same code.
add_library(ehctl_cli_core STATIC
  param_schema.cpp
  parameters.cpp
  scenario_choice.cpp
  friction_params_yaml.cpp
  ehb_compensator_file.cpp
  commands/params.cpp
  ecu_calibration.cpp
  pil_hil.cpp
  commands/friction.cpp
  commands/identify.cpp
  commands/identify_rig_ehb.cpp
  commands/ehs_compensator.cpp
  fis_parser.cpp
  commands/fuzzy.cpp
  commands/reproduce.cpp
  commands/reproduce_ehb.cpp
  commands/reproduce_ehb_float.cpp
  commands/reproduce_ehb_modes.cpp
  commands/reproduce_ehs.cpp
  commands/reproduce_ehs_identification.cpp
  commands/sim.cpp
  commands/hil.cpp
  commands/hil_netns.cpp
  commands/hil_process.cpp
  commands/campaign.cpp
  commands/sim_output.cpp
  ehb_params_yaml.cpp
  commands/identify_ps_curve.cpp
  ehs_params_yaml.cpp
  dcm_params_yaml.cpp)
target_include_directories(ehctl_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehctl_cli_core PUBLIC ehctl_sim CLI11::CLI11 ${EHCTL_YAML_TARGET}
                      nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(ehctl_cli_core PRIVATE ${EHCTL_WARNINGS})
ehctl_unity_build(ehctl_cli_core 8)
# reproduce finds scripts/plot_reproduce.py here unless $EHCTL_PLOT_SCRIPT says otherwise.
target_compile_definitions(ehctl_cli_core PRIVATE EHCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ehctl_cli main.cpp)
set_target_properties(ehctl_cli PROPERTIES OUTPUT_NAME ehctl)
target_link_libraries(ehctl_cli PRIVATE ehctl_cli_core)
target_compile_options(ehctl_cli PRIVATE ${EHCTL_WARNINGS})

install(TARGETS ehctl_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
