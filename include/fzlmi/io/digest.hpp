#pragma once
/// @file
/// Digests that bind a certificate to the config it certifies: SHA-256 (FIPS 180-4, by
/// OpenSSL's libcrypto) of the canonical text of chosen sections of a config
/// (Config::CanonicalText), so that comments, key order, spacing and number spelling do
/// not change it, but any value does.

#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// Lower-case hex SHA-256 of `bytes`.
std::string Sha256Hex(const std::string& bytes);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
