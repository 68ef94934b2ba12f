"""The HIL bridge's message authentication on the Python side (the same as
bridge/src/message_auth.hpp): every message ends in `freshness_ns` (the sender's
CLOCK_MONOTONIC at publish, strictly increasing) and `mac`, HMAC-SHA-256 with the run's
32-byte key over every encoded byte before the MAC, truncated to 16 bytes. Standard
library only (hmac, hashlib)."""
import hashlib
import hmac
import os
import stat
import time

KEY_BYTES = 32
MAC_BYTES = 16


def read_key(path):
    """The run's key: exactly 32 bytes in a file that neither group nor others may read
    (as the nodes require). ValueError naming the rule otherwise."""
    st = os.stat(path)
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{path}: not a regular file")
    if st.st_mode & 0o077:
        raise ValueError(f"{path}: group or others may access it (needs mode 0600)")
    data = open(path, "rb").read()
    if len(data) != KEY_BYTES:
        raise ValueError(f"{path}: holds {len(data)} bytes, a key is {KEY_BYTES}")
    return data


def write_key(path, key):
    """Write `key` to a new file only its owner can read."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "wb") as f:
        f.write(key)


def mac(key, data):
    """The MAC of encoded message `data` (its last MAC_BYTES bytes are the MAC field)."""
    return hmac.new(key, data[:-MAC_BYTES], hashlib.sha256).digest()[:MAC_BYTES]


def verify(key, data):
    return hmac.compare_digest(mac(key, data), data[-MAC_BYTES:])


class Signer:
    """Stamps and signs messages with one key (None: unsigned, an all-zero MAC)."""

    def __init__(self, key=None):
        self.key = key
        self.last = 0

    def encode(self, msg, freshness_ns=None):
        """`msg` encoded, with the next freshness value (or `freshness_ns`) and its MAC."""
        if freshness_ns is None:
            self.last = max(time.monotonic_ns(), self.last + 1)
            freshness_ns = self.last
        msg.freshness_ns = freshness_ns
        msg.mac = bytes(MAC_BYTES)
        data = msg.encode()
        if self.key is None:
            return data
        return data[:-MAC_BYTES] + mac(self.key, data)
