#pragma once
/// @file
/// Output files written so that a failure never leaves a truncated file behind:
/// the text goes to a temporary file in the destination's own folder, is fsync'd,
/// then renamed over the destination (atomic on POSIX file systems), and the
/// folder is fsync'd. An existing destination that is not a regular file (/dev/null,
/// a FIFO) is written in place instead. Until commit() the destination is untouched; on any failure
/// (or destruction without commit) the temporary file is removed.
///
/// Before a command does its work it calls check_outputs() with every output it
/// will write: two options naming the same file (also through "./", "..", hard or
/// symbolic links) are bad usage (InputError, exit 2), and each destination's
/// folder is probed for writing, so an unwritable output is reported before the
/// run (RunError, exit 1) rather than after it.

#include <string>
#include <utility>
#include <vector>

namespace ehctl::cli {

/// One destination being written ("-" = standard output, written directly).
class OutputFile {
 public:
  /// Creates the temporary file now; throws RunError when the folder is not
  /// writable or `path` is a directory.
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(const char* data, std::size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  /// Flush, fsync, rename into place; throws RunError if any step failed.
  void commit();
  const std::string& path() const { return path_; }

 private:
  void flush_buffer();

  std::string path_;
  std::string temp_;
  int fd_ = -1;
  bool direct_ = false;  ///< a device or pipe, written in place
  bool failed_ = false;
  int error_ = 0;
  std::string buffer_;
};

/// (option name, path) of every output of one command; empty paths are ignored.
using OutputList = std::vector<std::pair<std::string, std::string>>;

/// The checks above: distinct destinations (InputError), writable folders (RunError).
void check_outputs(const OutputList& outputs);

/// A folder `path` in which files will be written (`ehctl reproduce --out DIR`):
/// created if missing; RunError if that fails or it is not writable.
void check_output_folder(const std::string& path);

}  // namespace ehctl::cli
