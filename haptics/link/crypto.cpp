#include "haptics/link/crypto.hpp"

#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/kdf.h>
#include <openssl/params.h>
#include <openssl/rand.h>
#include <sys/stat.h>

#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "physics/core/error.hpp"

namespace telenano::link {

namespace {
int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

EVP_CIPHER_CTX* ctx_of(void* p) { return static_cast<EVP_CIPHER_CTX*>(p); }

// The 96-bit nonce of RFC 8439 from a 64-bit counter: 4 zero bytes, then the counter little-endian.
void nonce_bytes(std::uint64_t counter, unsigned char out[12]) {
  std::memset(out, 0, 12);
  for (int i = 0; i < 8; ++i) out[4 + i] = static_cast<unsigned char>(counter >> (8 * i));
}
}  // namespace

Key load_key_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw FileError(path, "cannot read the key file: " + std::string(std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) throw FileError(path, "the key file is not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO))
    throw FileError(path, "the key file is readable by group or others (chmod 600 it)");
  if (st.st_size > 4096) throw FileError(path, "the key file is larger than a key (64 hex digits)");
  std::ifstream in(path);
  if (!in) throw FileError(path, "cannot open the key file");
  std::stringstream text;
  text << in.rdbuf();
  std::string digits;
  for (char c : text.str())
    if (!std::isspace(static_cast<unsigned char>(c))) digits.push_back(c);
  if (digits.size() != 2 * kKeyBytes) throw FileError(path, "a key is 64 hexadecimal digits (openssl rand -hex 32)");
  Key key;
  for (std::size_t i = 0; i < kKeyBytes; ++i) {
    const int hi = hex_digit(digits[2 * i]), lo = hex_digit(digits[2 * i + 1]);
    if (hi < 0 || lo < 0) throw FileError(path, 2 * i, "not a hexadecimal digit in the key");
    key.bytes[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return key;
}

Key loopback_key() {
  // SHA-256("telenano loopback link: integrity, no secrecy"), written out so that it is published.
  static const Key key = [] {
    Key k;
    const char text[] = "telenano loopback link: integrity, no secrecy";
    unsigned int n = 0;
    EVP_Digest(text, sizeof text - 1, k.bytes.data(), &n, EVP_sha256(), nullptr);
    return k;
  }();
  return key;
}

void random_bytes(std::uint8_t* out, std::size_t n) {
  if (RAND_bytes(out, static_cast<int>(n)) != 1) throw std::runtime_error("RAND_bytes failed");
}

SessionKeys derive_session_keys(const Key& psk, const std::uint8_t* client_nonce, const std::uint8_t* server_nonce) {
  std::uint8_t salt[2 * kHelloNonceBytes];
  std::memcpy(salt, client_nonce, kHelloNonceBytes);
  std::memcpy(salt + kHelloNonceBytes, server_nonce, kHelloNonceBytes);
  EVP_KDF* kdf = EVP_KDF_fetch(nullptr, "HKDF", nullptr);
  if (!kdf) throw std::runtime_error("HKDF is not available in libcrypto");
  EVP_KDF_CTX* kctx = EVP_KDF_CTX_new(kdf);
  EVP_KDF_free(kdf);
  if (!kctx) throw std::runtime_error("EVP_KDF_CTX_new failed");
  auto derive = [&](const char* channel) {
    std::string info = std::string("telenano link v1 ") + channel;
    char digest[] = "SHA256";
    OSSL_PARAM params[] = {
        OSSL_PARAM_construct_utf8_string(OSSL_KDF_PARAM_DIGEST, digest, 0),
        OSSL_PARAM_construct_octet_string(OSSL_KDF_PARAM_KEY, const_cast<std::uint8_t*>(psk.bytes.data()), kKeyBytes),
        OSSL_PARAM_construct_octet_string(OSSL_KDF_PARAM_SALT, salt, sizeof salt),
        OSSL_PARAM_construct_octet_string(OSSL_KDF_PARAM_INFO, info.data(), info.size()),
        OSSL_PARAM_construct_end()};
    Key k;
    if (EVP_KDF_derive(kctx, k.bytes.data(), kKeyBytes, params) != 1) {
      EVP_KDF_CTX_free(kctx);
      throw std::runtime_error("HKDF derivation failed");
    }
    return k;
  };
  SessionKeys keys;
  keys.master_to_slave = derive("udp master to slave");
  keys.slave_to_master = derive("udp slave to master");
  keys.client_to_server = derive("tcp client to server");
  keys.server_to_client = derive("tcp server to client");
  EVP_KDF_CTX_free(kctx);
  return keys;
}

Aead::Aead(const Key& key) : key_(key) {
  ctx_ = EVP_CIPHER_CTX_new();
  if (!ctx_) throw std::runtime_error("EVP_CIPHER_CTX_new failed");
}

Aead::~Aead() { EVP_CIPHER_CTX_free(ctx_of(ctx_)); }

bool Aead::seal(std::uint64_t nonce, const std::uint8_t* ad, std::size_t ad_size, const std::uint8_t* plain,
                std::size_t n, std::uint8_t* out) noexcept {
  EVP_CIPHER_CTX* c = ctx_of(ctx_);
  unsigned char iv[12];
  nonce_bytes(nonce, iv);
  int len = 0;
  if (EVP_EncryptInit_ex(c, EVP_chacha20_poly1305(), nullptr, key_.bytes.data(), iv) != 1) return false;
  if (ad_size && EVP_EncryptUpdate(c, nullptr, &len, ad, static_cast<int>(ad_size)) != 1) return false;
  if (n && EVP_EncryptUpdate(c, out, &len, plain, static_cast<int>(n)) != 1) return false;
  if (EVP_EncryptFinal_ex(c, out + n, &len) != 1) return false;
  return EVP_CIPHER_CTX_ctrl(c, EVP_CTRL_AEAD_GET_TAG, kAeadTagBytes, out + n) == 1;
}

bool Aead::open(std::uint64_t nonce, const std::uint8_t* ad, std::size_t ad_size, const std::uint8_t* in,
                std::size_t n, std::uint8_t* plain) noexcept {
  EVP_CIPHER_CTX* c = ctx_of(ctx_);
  unsigned char iv[12];
  nonce_bytes(nonce, iv);
  int len = 0;
  if (EVP_DecryptInit_ex(c, EVP_chacha20_poly1305(), nullptr, key_.bytes.data(), iv) != 1) return false;
  if (ad_size && EVP_DecryptUpdate(c, nullptr, &len, ad, static_cast<int>(ad_size)) != 1) return false;
  if (n && EVP_DecryptUpdate(c, plain, &len, in, static_cast<int>(n)) != 1) return false;
  unsigned char tag[kAeadTagBytes];
  std::memcpy(tag, in + n, kAeadTagBytes);
  if (EVP_CIPHER_CTX_ctrl(c, EVP_CTRL_AEAD_SET_TAG, kAeadTagBytes, tag) != 1) return false;
  return EVP_DecryptFinal_ex(c, plain + n, &len) == 1;
}

}  // namespace telenano::link
