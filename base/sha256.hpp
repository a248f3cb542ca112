// SHA-256 of a byte string as 64 lowercase hex digits (OpenSSL EVP), for the bundle checksum.
//   std::string h = sha256_hex(bytes);   // "e3b0c442..." for ""
// Thread safety: pure function.
#pragma once

#include <string>

namespace curbside {

[[nodiscard]] std::string sha256_hex(const std::string& bytes);

}  // namespace curbside
