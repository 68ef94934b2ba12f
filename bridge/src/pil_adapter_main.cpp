// pil_adapter: the controller end of the LCM bridge with the controller step run by an
// ECU image (examples/ecu_m4f) under QEMU: starts QEMU, checks that the image was
// built from the same parameters, then answers each sensor message as controller_node
// does, through the image's UART. Runs until SIGINT/SIGTERM, then writes its summary.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "csv.hpp"
#include "ecu_calibration.hpp"
#include "errors.hpp"
#include "node_main.hpp"
#include "pil_adapter.hpp"

using namespace ehctl;
using namespace ehctl::bridge;

namespace {

// Images built next to this program: <build>/bridge/pil_adapter → <build>/ecu_m4f/.
std::string default_firmware_dir() {
  if (const char* dir = std::getenv("EHCTL_ECU_DIR")) return dir;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("ecu_m4f") : (self.parent_path().parent_path() / "ecu_m4f").string();
}

std::string hex4(unsigned v) {
  char t[8];
  std::snprintf(t, sizeof t, "0x%04X", v);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pil_adapter: the ECU image under QEMU (mps2-an386, -icount shift=0) as the "
               "controller of the LCM bridge: EHCTL_EHB_SENSORS -> the image's UART -> "
               "EHCTL_EHB_COMMAND (or the EHS channels with an ehs-* scenario)"};
  CommonNodeOptions common;
  PilLinkOptions link_options;
  double duration = 0;
  add_common_options(app, common);
  app.add_option("--firmware", link_options.firmware,
                 "the image (default: ehb_smc.elf or ehs_fuzzy.elf in $EHCTL_ECU_DIR, else "
                 "<build>/ecu_m4f)")
      ->type_name("ELF");
  app.add_option("--qemu", link_options.qemu, "QEMU system emulator (default qemu-system-arm)");
  app.add_option("--duration", duration, "stop after this many seconds (default: until SIGINT/SIGTERM)");

  return run_node(app, argc, argv, [&]() -> int {
    // The image's chain, and the parameters its calibration must have been built from.
    const auto choice = cli::pil_scenario_choice(common.scenario, common.friction_comp);
    if (!common.controller.empty() && common.controller != choice.controller)
      throw cli::InputError("--controller " + common.controller + ": the image runs " +
                            choice.controller);
    // The adapter speaks the image's sample and reply frames: one per ECU image.
    const pil::Image want_image = choice.plant == "ehs" ? pil::Image::kEhsFuzzy : pil::Image::kEhbSmc;
    const bool fuzzy_image = want_image == pil::Image::kEhsFuzzy;
    const auto ehb_options = fuzzy_image ? sim::EhbScenarioOptions{} : scenario_options(common);
    const auto ehs_options = fuzzy_image ? ehs_scenario_options(common) : sim::EhsScenarioOptions{};
    const auto expected = cli::ecu_calibration_header(choice.parameter_set(), common.params);
    if (link_options.firmware.empty())
      link_options.firmware = default_firmware_dir() + "/" + cli::pil_image_file(choice);

    const MessageAuth auth = node_auth(common);
    install_stop_handlers();
    const nlohmann::json rt = apply_rt(common, "pil_adapter");
    PilLink link(link_options);
    if (link.hello().image != want_image)
      throw cli::InputError("--firmware " + link_options.firmware + ": not the " +
                            cli::pil_image_file(choice) + " image");
    if (link.hello().calibration_id != expected.id)
      throw cli::InputError(
          "--firmware " + link_options.firmware + ": built from other parameters (calibration " +
          hex4(link.hello().calibration_id) + ", these give " + hex4(expected.id) +
          "); rebuild the images with the same --params/--set (EHCTL_PARAMS_ARGS)");

    Lcm lcm(common.lcm_url);
    std::unique_ptr<ControllerLoop> node_ptr;
    PilStepStats* stats = nullptr;
    if (fuzzy_image) {
      auto n = std::make_unique<PilEhsNode>(lcm, ehs_options, link, auth);
      stats = &n->stats();
      node_ptr = std::move(n);
    } else {
      auto n = std::make_unique<PilEhbNode>(lcm, ehb_options, link, auth);
      stats = &n->stats();
      node_ptr = std::move(n);
    }
    nlohmann::json summary = serve_samples(lcm, *node_ptr, auth, duration, rt);
    summary["pil"] = {{"firmware", link_options.firmware},
                      {"image", cli::pil_image_file(choice)},
                      {"calibration_id", hex4(link.hello().calibration_id)},
                      {"instructions_per_systick_count", link.instructions_per_count()},
                      {"step_instructions", percentiles_json(stats->instructions)},
                      {"stack_used_bytes", stats->stack_used_max},
                      {"link_crc_errors", link.crc_errors()}};
    if (!common.summary.empty()) cli::write_text_file(common.summary, summary.dump(2) + "\n");
    return cli::kExitOk;
  });
}
