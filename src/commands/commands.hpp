#pragma once
/// @file
/// One function per subcommand: it adds the subcommand, its options and its run
/// callback to the app. Callbacks throw InputError (exit 2) or RunError (exit 1).
/// A new command is a new file here plus one line in main.cpp.

namespace CLI {
class App;
}

namespace ehctl::cli {

void register_params_command(CLI::App& app);
void register_friction_command(CLI::App& app);
void register_identify_command(CLI::App& app);
void register_fuzzy_command(CLI::App& app);
void register_sim_command(CLI::App& app);
void register_reproduce_command(CLI::App& app);
void register_hil_command(CLI::App& app);
void register_campaign_command(CLI::App& app);

}  // namespace ehctl::cli
