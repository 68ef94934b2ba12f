#include "message_auth.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "errors.hpp"

namespace ehctl::bridge {

MessageAuth::MessageAuth(const Key& key) : enabled_(true) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium failed to initialise");
  crypto_auth_hmacsha256_init(&keyed_, key.data(), key.size());
}

void MessageAuth::mac(const std::uint8_t* data, int size,
                      std::uint8_t out[crypto_auth_hmacsha256_BYTES]) const {
  crypto_auth_hmacsha256_state state = keyed_;
  crypto_auth_hmacsha256_update(&state, data, static_cast<unsigned long long>(size - kMacBytes));
  crypto_auth_hmacsha256_final(&state, out);
}

void MessageAuth::sign(std::uint8_t* data, int size) const {
  if (size < kMacBytes) return;
  std::uint8_t out[crypto_auth_hmacsha256_BYTES];
  mac(data, size, out);
  std::memcpy(data + size - kMacBytes, out, kMacBytes);
}

bool MessageAuth::verify(const std::uint8_t* data, int size) const {
  if (size < kMacBytes) return false;
  std::uint8_t out[crypto_auth_hmacsha256_BYTES];
  mac(data, size, out);
  return sodium_memcmp(out, data + size - kMacBytes, kMacBytes) == 0;
}

MessageAuth::Key read_key_file(const std::string& path) {
  const auto bad = [&](const std::string& why) {
    return cli::InputError("--key-file " + path + ": " + why);
  };
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw bad(std::strerror(errno));
  struct Close {
    int fd;
    ~Close() { close(fd); }
  } closer{fd};
  struct stat st {};
  if (fstat(fd, &st) != 0) throw bad(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw bad("not a regular file");
  if (st.st_uid != geteuid()) throw bad("not owned by this user");
  if ((st.st_mode & 077) != 0) throw bad("group or others may access it (needs mode 0600)");
  if (st.st_size != MessageAuth::kKeyBytes)
    throw bad("holds " + std::to_string(st.st_size) + " bytes, a key is " +
              std::to_string(MessageAuth::kKeyBytes));
  MessageAuth::Key key{};
  if (read(fd, key.data(), key.size()) != static_cast<ssize_t>(key.size()))
    throw bad("short read");
  return key;
}

}  // namespace ehctl::bridge
