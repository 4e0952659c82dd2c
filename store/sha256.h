// store/sha256.h: SHA-256 content hashes (OpenSSL's EVP interface), the key of a CDM file and
// the check of an output.
#pragma once
#include <string>
#include <string_view>

namespace apsis::store {

// SHA-256 of `bytes`, as 64 lower-case hex digits.
std::string sha256_hex(std::string_view bytes);

// SHA-256 of a file's bytes (read in pieces). Raises InputError naming the path when it cannot
// be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace apsis::store
