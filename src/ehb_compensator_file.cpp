#include "ehb_compensator_file.hpp"

#include <limits>

#include "input_limits.hpp"
#include "param_schema.hpp"

namespace ehctl::cli {

std::string ehb_compensator_yaml(const friction::FourLine<double>::Params& four_line,
                                 const std::vector<std::string>& header) {
  ParamSchema schema;
  auto copy = four_line;
  register_fields(schema, "controller.compensator", copy);
  return schema.to_yaml("controller.compensator", header, [](const ParamSchema::Field& f) {
    const auto bracket = f.comment.find(']');
    return (bracket == std::string::npos ? f.comment : f.comment.substr(0, bracket + 1)) +
           ", identified on the rig (ehctl identify rig ehb)";
  });
}

friction::FourLine<double>::Params read_ehb_compensator_file(const std::string& path) {
  constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
  friction::FourLine<double>::Params p;
  for (auto* b : {&p.positive, &p.negative})
    *b = {kMissing, kMissing, kMissing, kMissing, kMissing};  // every key must be given
  ParamSchema schema;
  register_fields(schema, "controller.compensator", p);
  schema.load_yaml_text(
      read_bounded_text(path, InputLimits::kMaxSmallFileBytes, "compensator file"), path);
  schema.validate();
  return p;
}

}  // namespace ehctl::cli
