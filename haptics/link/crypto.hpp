// The link's cryptography, all of it from OpenSSL (libcrypto), none of it
// home-made (docs/network.md "Security"):
//  - a pre-shared 256-bit key, from a key file (64 hex digits; the file may
//    not be readable by group or others), or on loopback without a key file
//    the published loopback key (integrity against stray and garbage
//    input, no secrecy: anyone on the machine can talk to a loopback server);
//  - per-session keys from HKDF-SHA256 (RFC 5869) over the pre-shared key,
//    salted with both ends' 32-byte random nonces of the TCP hello, one key
//    per channel and direction, so nothing recorded from one session opens
//    or replays into another;
//  - ChaCha20-Poly1305 (RFC 8439) for every datagram and every TCP message:
//    the clear header is the associated data, the nonce is the sender's
//    sequence number (datagrams) or message counter (TCP), never reused
//    under one key.
// Sealing and opening allocate nothing after construction (one cipher
// context each); they run on the link threads, never in a loop tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "physics/core/no_copy.hpp"

namespace telenano::link {

constexpr std::size_t kKeyBytes = 32, kHelloNonceBytes = 32, kAeadTagBytes = 16;

struct Key {
  std::array<std::uint8_t, kKeyBytes> bytes{};
  bool operator==(const Key& other) const = default;
};

// The key file: 64 hexadecimal digits (whitespace around them allowed),
// mode without group/other permissions. telenano::FileError naming the file
// and why (missing, too open, not 64 hex digits).
Key load_key_file(const std::string& path);
// The published loopback key (see above).
Key loopback_key();
// Cryptographically random bytes (RAND_bytes); std::runtime_error on failure.
void random_bytes(std::uint8_t* out, std::size_t n);

struct SessionKeys {
  Key master_to_slave;   // UDP, master stream and heartbeats
  Key slave_to_master;   // UDP, slave stream and heartbeats (and observer frames, with the observer's session)
  Key client_to_server;  // TCP
  Key server_to_client;  // TCP
};
// HKDF-SHA256(psk, salt = client_nonce || server_nonce, info = "telenano link v1 " + channel name).
SessionKeys derive_session_keys(const Key& psk, const std::uint8_t* client_nonce, const std::uint8_t* server_nonce);

// One direction of ChaCha20-Poly1305 under one key.
class Aead : core::NoCopy {
 public:
  explicit Aead(const Key& key);
  ~Aead();

  // out = ciphertext (n bytes) followed by the 16-byte tag. False on an
  // internal failure.
  bool seal(std::uint64_t nonce, const std::uint8_t* ad, std::size_t ad_size, const std::uint8_t* plain,
            std::size_t n, std::uint8_t* out) noexcept;
  // in = ciphertext (n bytes) + tag; plain gets n bytes. False unless the
  // tag verifies (plain is then unspecified).
  bool open(std::uint64_t nonce, const std::uint8_t* ad, std::size_t ad_size, const std::uint8_t* in, std::size_t n,
            std::uint8_t* plain) noexcept;

 private:
  void* ctx_ = nullptr;  // EVP_CIPHER_CTX
  Key key_;
};

}  // namespace telenano::link
