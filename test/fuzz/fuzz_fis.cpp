// libFuzzer harness: the .fis parser (read_fis of src/fis_parser.hpp) and the engine
// built from what it accepts, evaluated at the middle and the corners of the inputs'
// ranges. Only InputError may come out; every output must be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "errors.hpp"
#include "fis_parser.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ehctl::fuzz::InputFile file;
  const std::string& path = file.write(data, size);
  try {
    const ehctl::cli::FisSystem system = ehctl::cli::read_fis(path);
    const auto engine = ehctl::cli::make_engine(system);
    for (int corner = 0; corner < 3; ++corner) {
      ehctl::cli::FisEngine::Inputs x{};
      for (std::size_t i = 0; i < system.inputs.size(); ++i) {
        const auto& v = system.inputs[i];
        x[i] = corner == 0 ? v.minimum : corner == 1 ? v.maximum : 0.5 * (v.minimum + v.maximum);
      }
      const auto result = engine->evaluate(x);
      for (std::size_t j = 0; j < system.outputs.size(); ++j)
        if (!std::isfinite(result.outputs[j])) std::abort();
    }
  } catch (const ehctl::cli::InputError&) {
  }
  return 0;
}
