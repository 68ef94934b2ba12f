// `ehctl identify rig ehb`: paper A §5.2's friction sweep on the simulated EHB rig
// (sim/ehb_rig_identification.hpp), written as the controller's compensator file.
#include <string>
#include <vector>

#include "ehb_compensator_file.hpp"
#include "commands/identify_rig.hpp"
#include "csv.hpp"
#include "number_format.hpp"
#include "sim/ehb_rig_identification.hpp"

namespace ehctl::cli {

void identify_rig_ehb(const ParamOptions& params, const std::string& out) {
  const auto store = load_parameters(params, "ehb");
  const sim::EhbScenarioOptions options = store->values().ehb.scenario_options();
  const auto r = sim::run_ehb_rig_identification(options);
  const auto& id = options.identification;
  std::vector<std::string> header = {
      "ehctl identify rig ehb: paper A 5.2 friction sweep on the simulated rig",
      "rig: master cylinder vented, PI velocity loop on the encoder (" +
          format_double(id.loop_bandwidth) + " rad/s), speeds +-5.." +
          format_double(id.v_max * 1e3) + " mm/s in 5 mm/s steps, " +
          std::to_string(id.repetitions) + " runs each (" + std::to_string(r.runs) +
          " runs, " + format_double(std::round(r.simulated_s * 10) / 10) + " s simulated)",
      "friction = commanded torque - J*dw/dt - B*w - c_p*p (nominal model, rig sensors only)",
      "rms residual of the four lines: positive " + format_double(r.rms_positive) +
          " N*m, negative " + format_double(r.rms_negative) + " N*m",
      "measured means (piston speed mm/s: friction N*m):"};
  std::string line;
  for (std::size_t i = 0; i < r.v.size(); ++i) {
    char cell[48];
    std::snprintf(cell, sizeof cell, " %.1f:%.5f", r.v[i] * 1e3, r.f[i]);
    line += cell;
    if (line.size() > 70 || i + 1 == r.v.size()) {
      header.push_back(" " + line);
      line.clear();
    }
  }
  header.push_back("Use it with ehctl sim|hil --compensator FILE.");
  write_text_file(out, cli::ehb_compensator_yaml(r.four_line, header));
}

}  // namespace ehctl::cli
