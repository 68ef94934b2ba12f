#pragma once
// A fixed run key for the in-process node tests that authenticate their messages.
#include <cstddef>
#include <cstdint>

#include "message_auth.hpp"

namespace ehctl::bridge::test {

inline MessageAuth test_auth() {
  MessageAuth::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(7 * i + 1);
  return MessageAuth(key);
}

}  // namespace ehctl::bridge::test
