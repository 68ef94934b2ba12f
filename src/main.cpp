// ehctl: the host command-line tool. Subcommands register themselves (commands/);
// this file owns the exit-status contract (docs/interfaces.md).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "commands/commands.hpp"
#include "ehctl/version.hpp"
#include "errors.hpp"
#include "input_limits.hpp"

int main(int argc, char** argv) {
  using namespace ehctl::cli;
  CLI::App app{"ehctl " EHCTL_VERSION_STRING
               ": friction-compensated control of electro-hydraulic actuators"};
  app.set_version_flag("--version", EHCTL_VERSION_STRING, "print the version and exit");
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success; 2 bad usage or bad input (the message names the file and\n"
      "line:column, or the parameter key); 1 a failure while running.\n"
      "Parameters: every command that uses them takes --params FILE (YAML, format printed by\n"
      "`ehctl params friction`; any subset of keys) and repeatable --set dotted.key=value,\n"
      "applied after the file, e.g. --set friction.lugre.positive.f_c=170. Values are SI\n"
      "magnitudes; the positive/negative branch gives the sign. Unknown keys, non-numbers and\n"
      "non-physical values (validate()) are errors (exit 2).\n"
      "Numbers written to CSV and YAML are the shortest decimal that reads back to the same\n"
      "double (at most 17 significant digits). '-' as a file name means stdin/stdout.\n"
      "Run `ehctl COMMAND --help` for a command's options.\n" +
      input_limits_text());

  register_params_command(app);
  register_friction_command(app);
  register_identify_command(app);
  register_fuzzy_command(app);
  register_sim_command(app);
  register_reproduce_command(app);
  register_hil_command(app);
  register_campaign_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other one is bad usage.
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const RunError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitRunFailure;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitRunFailure;
  }
  return kExitOk;
}
