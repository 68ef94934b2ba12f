#pragma once
// Shared output of `ehctl sim` and `ehctl hil`: metrics JSON, the trace CSV and the
// human-readable metrics lines. A figure that does not exist for the run (a target
// never reached, a step figure of ehb-pedal) is null in JSON and "n/a" in text; any
// other non-finite metric is a failed run: the *_metrics_json functions throw
// RunError naming it (exit 1).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "sim/dcm_scenario.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

nlohmann::json ehb_metrics_json(const sim::EhbMetrics& m);
void write_ehb_trace_csv(const std::string& path, const sim::EhbTrace& trace);
nlohmann::json ehs_metrics_json(const sim::EhsMetrics& m);
void write_ehs_trace_csv(const std::string& path, const sim::EhsTrace& trace);
nlohmann::json dcm_metrics_json(const sim::DcmMetrics& m);
void write_dcm_trace_csv(const std::string& path, const sim::DcmTrace& trace);
/// "scenario ... seed ..." then one "key value" line per metric, 6 significant digits.
void print_metrics(std::ostream& out, const nlohmann::json& summary);

}  // namespace ehctl::cli
