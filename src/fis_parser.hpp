#pragma once
/// @file
/// Reader for MATLAB Fuzzy Logic Toolbox `.fis` files (Mamdani systems) and the
/// conversion to an ehctl fuzzy engine (host side: strings, vectors, exceptions).
///
/// Supported: Type='mamdani'; AndMethod 'min' | 'prod'; OrMethod 'max' | 'probor';
/// ImpMethod 'min' | 'prod'; AggMethod 'max'; DefuzzMethod 'centroid'; membership
/// functions 'trimf' [a b c] and 'trapmf' [a b c d]; rules "i1 i2 ..., o1 ... (w) : c"
/// with 0 = don't care / no consequent, a negative antecedent = NOT, c = 1 (AND) or
/// 2 (OR). Everything else — a missing section or key, an unknown key, MF type or
/// method, a wrong count or rule arity, a reversed range, an MF index out of range, a
/// negated consequent — is an InputError "file:line: message" (exit status 2).

#include <memory>
#include <string>
#include <vector>

#include "ehctl/control/fuzzy/engine.hpp"

namespace ehctl::cli {

struct FisMembership {
  std::string name;
  std::string type;  ///< "trimf" or "trapmf"
  std::vector<double> params;
  std::size_t line = 0;
};

struct FisVariable {
  std::string name;
  double minimum = 0;
  double maximum = 1;
  std::vector<FisMembership> terms;
  std::size_t line = 0;  ///< of the [InputN]/[OutputN] header
};

struct FisRule {
  std::vector<int> antecedents;  ///< 1-based MF index, 0 = don't care, < 0 = NOT
  std::vector<int> consequents;  ///< 1-based MF index, 0 = none
  double weight = 1;
  int connective = 1;  ///< 1 AND, 2 OR
  std::size_t line = 0;
};

struct FisSystem {
  std::string path;
  std::string name;
  std::string and_method = "min";
  std::string or_method = "max";
  std::string imp_method = "min";
  std::vector<FisVariable> inputs;
  std::vector<FisVariable> outputs;
  std::vector<FisRule> rules;
};

/// Capacities of the engine the tool builds from a .fis file.
using FisEngine = control::fuzzy::Engine<double, 8, 4, 16, 512>;

/// Parse and check `path` ("-" = standard input). Throws InputError naming file:line.
FisSystem read_fis(const std::string& path);

/// The engine for a parsed system (outputs default to the middle of their range when
/// no rule fires, as MATLAB's evalfis). Throws InputError if it exceeds FisEngine's
/// capacities.
std::unique_ptr<FisEngine> make_engine(const FisSystem& system);

}  // namespace ehctl::cli
