// libFuzzer harness: the YAML parameter loader with --set, as a command calls it
// (load_parameters of src/parameters.hpp). Input layout: byte 0 picks the parameter
// set (friction, ehb, ehs, dcm); the rest, split at NUL bytes, is the --params file
// followed by one --set KEY=VALUE per part. Only InputError may come out.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "errors.hpp"
#include "fuzz_input_file.hpp"
#include "parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ehctl::fuzz::InputFile file;
  if (size == 0) return 0;
  static const char* const kSets[] = {"friction", "ehb", "ehs", "dcm"};
  const char* set = kSets[data[0] % 4];
  std::vector<std::string> parts(1);
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == 0)
      parts.emplace_back();
    else
      parts.back() += static_cast<char>(data[i]);
  }
  ehctl::cli::ParamOptions options;
  options.file = file.write(parts.front());
  options.sets.assign(parts.begin() + 1, parts.end());
  try {
    (void)ehctl::cli::load_parameters(options, set);
  } catch (const ehctl::cli::InputError&) {
  }
  return 0;
}
