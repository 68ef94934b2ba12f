#pragma once
// The fuzz input as a file the parsers can open by name: an in-memory file
// (memfd_create), rewritten for every input, opened through /proc/self/fd/N. No disk
// traffic, so a harness runs at the parser's speed.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace ehctl::fuzz {

class InputFile {
 public:
  InputFile() : fd_(memfd_create("ehctl-fuzz", MFD_CLOEXEC)) {
    if (fd_ < 0) std::abort();
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  /// Replace the file's content; its path stays the same.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    if (ftruncate(fd_, 0) != 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    return path_;
  }
  const std::string& write(const std::string& text) {
    return write(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  }

 private:
  int fd_;
  std::string path_;
};

}  // namespace ehctl::fuzz
