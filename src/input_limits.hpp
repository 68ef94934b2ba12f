#pragma once
/// @file
/// Bounded reading of the tool's input files, so that no input — a huge file, an
/// endless pipe, /dev/zero — makes a command run or grow without end. Each limit is
/// a stated cap (printed by `ehctl --help` and the README); going over it is an
/// InputError naming the file and the limit (exit status 2).
///
/// Text files hold no NUL byte: one is refused at once ("binary file"), which is
/// also what stops /dev/zero within its first read.

#include <cstddef>
#include <fstream>
#include <istream>
#include <string>

namespace ehctl::cli {

/// Caps on every input file.
struct InputLimits {
  /// Longest line of a CSV file [bytes] (also the longest header).
  static constexpr std::size_t kMaxLineBytes = std::size_t(1) << 20;
  /// Most data rows of a CSV table.
  static constexpr std::size_t kMaxCsvRows = 4'000'000;
  /// Largest CSV file [bytes].
  static constexpr std::size_t kMaxCsvBytes = std::size_t(256) << 20;
  /// Largest parameter (YAML) or .fis file [bytes].
  static constexpr std::size_t kMaxSmallFileBytes = std::size_t(4) << 20;
};

/// The name of an input file in messages: "<stdin>" for "-".
std::string display_name(const std::string& path);

/// One line "the limits of input files" for --help footers and messages.
std::string input_limits_text();

/// Lines of a text file ("-" = standard input), read in blocks: a line longer than
/// `max_line_bytes`, more than `max_bytes` in all, or a NUL byte is an InputError
/// "name:line: ...". A line is handed out without its '\n' (a '\r' before it stays,
/// as with std::getline). A directory is refused when opened.
class LineReader {
 public:
  LineReader(const std::string& path, std::size_t max_line_bytes, std::size_t max_bytes);
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// The next line in `line`; false at the end of the input.
  bool next(std::string& line);
  /// 1-based number of the line last returned.
  std::size_t line_number() const { return line_number_; }
  /// The file's name as messages show it ("<stdin>" for "-").
  const std::string& name() const { return name_; }

 private:
  bool fill();

  std::string name_;
  std::ifstream file_;
  std::istream* in_ = nullptr;
  std::size_t max_line_, max_bytes_;
  std::size_t total_ = 0, line_number_ = 0;
  std::string buffer_;
  std::size_t pos_ = 0;
  bool eof_ = false;
};

/// The whole text of `path` ("-" = standard input), at most `max_bytes`; NUL bytes
/// refused. `what` names the kind of file in messages ("parameter file").
std::string read_bounded_text(const std::string& path, std::size_t max_bytes, const char* what);

}  // namespace ehctl::cli
