#pragma once
/// @file
/// Reader and writer of MATLAB Fuzzy Logic Toolbox `.fis` files and the conversion to
/// and from an ehctl fuzzy engine (host side: strings, vectors, exceptions).
///
/// Supported: Type 'mamdani' | 'sugeno'; AndMethod 'min' | 'prod'; OrMethod 'max' |
/// 'probor'; ImpMethod 'min' | 'prod'; AggMethod 'max' | 'sum' | 'probor';
/// DefuzzMethod 'centroid' | 'bisector' | 'mom' | 'som' | 'lom' (Mamdani), 'wtaver' |
/// 'wtsum' (Sugeno); every MATLAB membership function (term.hpp), with MATLAB's
/// zero-padded parameter rows; Sugeno outputs 'constant' [z] and 'linear'
/// [p1 … pn r]; rules "i1 i2 ..., o1 ... (w) : c" with 0 = don't care / no
/// consequent, a negative antecedent = NOT, c = 1 (AND) or 2 (OR). Everything else — a
/// missing section or key, an unknown key, MF type or method, a wrong count or rule
/// arity, a reversed range, an MF index out of range, a negated consequent, a file or
/// line over the size caps — is an InputError "file:line: message" (exit status 2).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ehctl/control/fuzzy/engine.hpp"

namespace ehctl::cli {

struct FisMembership {
  std::string name;
  std::string type;  ///< MATLAB name: "trimf", "gaussmf", ... or Sugeno "constant" / "linear"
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
  std::string type = "mamdani";
  std::string and_method = "min";
  std::string or_method = "max";
  std::string imp_method = "min";
  std::string agg_method = "max";
  std::string defuzz_method = "centroid";
  std::vector<FisVariable> inputs;
  std::vector<FisVariable> outputs;
  std::vector<FisRule> rules;
};

/// Capacities of the engine the tool builds from a .fis file.
using FisEngine = control::fuzzy::Engine<double, 8, 4, 64, 512>;

/// Parse and check `path` ("-" = standard input). Throws InputError naming file:line.
FisSystem read_fis(const std::string& path);

/// The shape of a MATLAB membership function name, if it is one.
std::optional<control::fuzzy::TermShape> shape_of(const std::string& matlab_type);
/// "trimf, trapmf, ..." for messages.
std::string supported_shapes();

/// A system as built in C++ (the Params of a FisEngine), with variable and term names.
struct FisNames {
  std::string system = "system";
  std::vector<std::string> inputs, outputs;            ///< default "input1", ...
  std::vector<std::vector<std::string>> input_terms;   ///< default "mf1", ...
  std::vector<std::vector<std::string>> output_terms;
};

/// The .fis text of an engine's parameters (MATLAB's format, numbers printed so that
/// they read back to the same double): read_fis ∘ write_fis is the identity.
std::string write_fis(const FisEngine::Params& params, const FisNames& names);

/// The Params of a parsed system (what make_engine builds from).
FisEngine::Params make_params(const FisSystem& system);

/// The engine for a parsed system (outputs default to the middle of their range when
/// no rule fires, as MATLAB's evalfis). Throws InputError if it exceeds FisEngine's
/// capacities.
std::unique_ptr<FisEngine> make_engine(const FisSystem& system);

}  // namespace ehctl::cli
