// libFuzzer harness: the CSV reader (src/csv.*) on arbitrary bytes, then every column
// of the header read as numbers and as integers. Only InputError may come out.
#include <cstddef>
#include <cstdint>

#include "csv.hpp"
#include "errors.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ehctl::fuzz::InputFile file;
  const std::string& path = file.write(data, size);
  try {
    const auto table = ehctl::cli::CsvTable::read(path);
    for (const auto& name : table.header()) {
      try {
        (void)table.numbers(name);
        (void)table.integers(name);
      } catch (const ehctl::cli::InputError&) {
      }
    }
    if (table.row_count() > 0) (void)table.where(table.row_count() - 1, table.header().front());
  } catch (const ehctl::cli::InputError&) {
  }
  return 0;
}
