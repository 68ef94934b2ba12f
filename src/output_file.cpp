#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "errors.hpp"

namespace ehctl::cli {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBufferBytes = 1 << 16;

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string reason(int error) { return std::strerror(error); }

void fsync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename itself succeeded; durability is best effort here
  (void)::fsync(fd);
  ::close(fd);
}

// A name for `path` that two spellings of one file share: the inode when the file
// exists, else the canonical folder plus the file name.
std::string identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0)
    return "inode:" + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  std::error_code ec;
  const fs::path p(path);
  fs::path canonical = fs::weakly_canonical(p.parent_path().empty() ? fs::path(".") : p.parent_path(), ec);
  if (ec) canonical = p.parent_path();
  return "path:" + (canonical / p.filename()).lexically_normal().string();
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") return;
  std::error_code ec;
  if (fs::is_directory(path_, ec))
    throw InputError(path_ + ": is a directory; an output must be a file");
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    // A device or pipe (/dev/null, /dev/stdout, a FIFO) is written in place: renaming
    // a file over it would replace the device node.
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) {
      const int e = errno;
      throw RunError(path_ + ": cannot open file for writing (" + reason(e) + ")");
    }
    direct_ = true;
    buffer_.reserve(kBufferBytes);
    return;
  }
  const fs::path dest(path_);
  temp_ = (fs::path(folder_of(path_)) / ("." + dest.filename().string() + ".tmp-XXXXXX")).string();
  fd_ = ::mkostemp(temp_.data(), O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    temp_.clear();
    throw RunError(path_ + ": cannot open file for writing (" + reason(e) + ")");
  }
  // mkstemp makes the file 0600; an output gets the usual 0666 & ~umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  (void)::fchmod(fd_, 0666 & ~mask);
  buffer_.reserve(kBufferBytes);
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

void OutputFile::flush_buffer() {
  const char* p = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0 && !failed_) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      error_ = errno;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void OutputFile::write(const char* data, std::size_t size) {
  if (path_ == "-") {
    std::cout.write(data, static_cast<std::streamsize>(size));
    return;
  }
  if (failed_) return;
  if (buffer_.size() + size > kBufferBytes) flush_buffer();
  if (size >= kBufferBytes) {
    buffer_.assign(data, size);
    flush_buffer();
    return;
  }
  buffer_.append(data, size);
}

void OutputFile::commit() {
  if (path_ == "-") {
    std::cout.flush();
    if (!std::cout) throw RunError("<stdout>: write failed");
    return;
  }
  if (fd_ < 0) throw RunError(path_ + ": already written");
  flush_buffer();
  if (direct_) {
    const bool ok = !failed_ && ::close(fd_) == 0;
    fd_ = -1;
    if (!ok) throw RunError(path_ + ": write failed (" + reason(failed_ ? error_ : errno) + ")");
    return;
  }
  if (!failed_ && ::fsync(fd_) != 0) {
    failed_ = true;
    error_ = errno;
  }
  if (::close(fd_) != 0 && !failed_) {
    failed_ = true;
    error_ = errno;
  }
  fd_ = -1;
  if (failed_) throw RunError(path_ + ": write failed (" + reason(error_) + "); nothing written");
  if (::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    throw RunError(path_ + ": cannot move the written file into place (" + reason(e) + ")");
  }
  temp_.clear();
  fsync_folder(folder_of(path_));
}

void check_outputs(const OutputList& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [option, path] = outputs[i];
    if (path.empty()) continue;
    for (std::size_t j = 0; j < i; ++j) {
      const auto& [other_option, other] = outputs[j];
      if (other.empty()) continue;
      const bool same = path == "-" || other == "-" ? path == other : identity(path) == identity(other);
      if (same) {
        throw InputError(option + " " + path + " and " + other_option + " " + other +
                         " name the same " + (path == "-" ? "output (standard output)" : "file") +
                         "; give each output its own file");
      }
    }
  }
  for (const auto& output : outputs) {
    if (output.second.empty() || output.second == "-") continue;
    const OutputFile probe(output.second);  // created and removed again
  }
}

void check_output_folder(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw RunError(path + ": cannot create the output folder (" + ec.message() + ")");
  if (!fs::is_directory(path, ec)) throw RunError(path + ": is not a folder");
  const OutputFile probe((fs::path(path) / "probe").string());
}

}  // namespace ehctl::cli
