#include "input_limits.hpp"

#include <cstring>
#include <filesystem>
#include <iostream>

#include "errors.hpp"

namespace ehctl::cli {
namespace {

constexpr std::size_t kBlock = 64 * 1024;

std::string mib(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

// A directory opens for reading on Linux and then fails every read.
void refuse_directory(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a file");
}

}  // namespace

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string input_limits_text() {
  return "Input limits: a CSV file holds at most " + std::to_string(InputLimits::kMaxCsvRows) +
         " data rows, " + mib(InputLimits::kMaxCsvBytes) + " and lines of at most " +
         mib(InputLimits::kMaxLineBytes) + "; a parameter (YAML) or .fis file at most " +
         mib(InputLimits::kMaxSmallFileBytes) + "; text files hold no NUL byte.";
}

LineReader::LineReader(const std::string& path, std::size_t max_line_bytes, std::size_t max_bytes)
    : name_(display_name(path)), max_line_(max_line_bytes), max_bytes_(max_bytes) {
  if (path == "-") {
    in_ = &std::cin;
  } else {
    refuse_directory(path);
    file_.open(path, std::ios::binary);
    if (!file_) throw InputError(path + ": cannot open file for reading");
    in_ = &file_;
  }
}

bool LineReader::fill() {
  if (eof_) return false;
  if (pos_ > 0) {
    buffer_.erase(0, pos_);
    pos_ = 0;
  }
  const std::size_t old = buffer_.size();
  buffer_.resize(old + kBlock);
  in_->read(&buffer_[old], static_cast<std::streamsize>(kBlock));
  const auto got = static_cast<std::size_t>(in_->gcount());
  buffer_.resize(old + got);
  if (in_->bad()) throw InputError(name_ + ": read error");
  if (got < kBlock) eof_ = true;
  if (std::memchr(buffer_.data() + old, '\0', got) != nullptr) {
    throw InputError(name_ + ":" + std::to_string(line_number_ + 1) +
                     ": NUL byte: this is not a text file");
  }
  total_ += got;
  if (total_ > max_bytes_) {
    throw InputError(name_ + ": larger than " + mib(max_bytes_) + ", the limit of an input file");
  }
  return got > 0;
}

bool LineReader::next(std::string& line) {
  for (;;) {
    const std::size_t newline = buffer_.find('\n', pos_);
    if (newline != std::string::npos) {
      if (newline - pos_ > max_line_) break;
      line.assign(buffer_, pos_, newline - pos_);
      pos_ = newline + 1;
      ++line_number_;
      return true;
    }
    if (buffer_.size() - pos_ > max_line_) break;
    if (!fill()) {
      if (pos_ >= buffer_.size()) return false;
      line.assign(buffer_, pos_, std::string::npos);  // last line without '\n'
      pos_ = buffer_.size();
      ++line_number_;
      return true;
    }
  }
  throw InputError(name_ + ":" + std::to_string(line_number_ + 1) + ": line longer than " +
                   mib(max_line_) + ", the limit of an input line");
}

std::string read_bounded_text(const std::string& path, std::size_t max_bytes, const char* what) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    refuse_directory(path);
    file.open(path, std::ios::binary);
    if (!file) throw InputError(path + ": cannot open " + what + " for reading");
    in = &file;
  }
  const std::string name = display_name(path);
  std::string text;
  char block[kBlock];
  for (;;) {
    in->read(block, static_cast<std::streamsize>(sizeof block));
    const auto got = static_cast<std::size_t>(in->gcount());
    if (in->bad()) throw InputError(name + ": read error");
    if (std::memchr(block, '\0', got) != nullptr)
      throw InputError(name + ": NUL byte: a " + what + " is a text file");
    if (text.size() + got > max_bytes)
      throw InputError(name + ": larger than " + mib(max_bytes) + ", the limit of a " + what);
    text.append(block, got);
    if (got < sizeof block) break;
  }
  return text;
}

}  // namespace ehctl::cli
