#include "commands/identify_ps_curve.hpp"

#include <string>

#include "csv.hpp"
#include "errors.hpp"
#include "number_format.hpp"
#include "param_schema.hpp"
#include "sim/ehb_ps_curve.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::cli {

void run_identify_ps_curve(const ParamOptions& params, const std::string& out) {
  auto store = load_parameters(params, "ehb");
  auto& o = store->values().ehb.options;
  const auto plant = sim::make_ehb_plant(o);
  auto base = o.controller.map;
  base.pedal_ratio = o.plant.pedal_ratio;
  const sim::PsCurveResult r = sim::measure_ps_curve(plant, base);
  if (!r.fit.status) {
    throw RunError(std::string("identify ps-curve: ") + r.fit.status.field() + ": " +
                   r.fit.status.rule());
  }
  o.controller.map = r.fit.params;
  const std::string how = "measured by ehctl identify ps-curve";
  const std::string stored_fit =
      "  identify_map: false   # use the map above as it is [-], written by ehctl identify "
      "ps-curve\n";
  write_text_file(
      out, store->schema().to_yaml(
               "controller.map",
               {"ehctl identify ps-curve: paper A 4.2 / Fig. 7 on the simulated brake: backup",
                "braking, slow push-rod ramp, master pressure vs push-rod stroke; a quadratic",
                "least-squares fitted to " + std::to_string(r.fit.points_used) +
                    " samples, the idle stroke its root.",
                "rms residual: " + format_double(r.fit.rms_residual) + " Pa",
                "Load it with --params FILE."},
               [&](const ParamSchema::Field& field) {
                 const bool fitted = field.key == "controller.map.idle_stroke" ||
                                     field.key == "controller.map.a" ||
                                     field.key == "controller.map.b";
                 return fitted ? field.comment + ", " + how : field.comment;
               }) + stored_fit);
}

}  // namespace ehctl::cli
