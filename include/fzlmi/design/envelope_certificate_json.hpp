#pragma once
/// @file
/// certificate.json of an envelope certificate (docs/config.md, "certificate.json"): the
/// document `fzlmi certify` writes and `fzlmi verify` and `fzlmi check` read. Reading is
/// strict (every key named on error) and trusts nothing: `check` recomputes every claim
/// from the config (design/envelope_check.hpp). In design, beside the type it serialises (the
/// library owns its reports), so io stays below design (docs/architecture.md).

#include <string>

#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The `kind` of an envelope certificate document.
inline constexpr const char* kEnvelopeCertificateKind = "fzlmi.envelope_certificate";

std::string EnvelopeCertificateToJson(const design::EnvelopeCertificate& c);
/// InputError "NAME: key 'a.b': problem" on malformed input.
design::EnvelopeCertificate EnvelopeCertificateFromJson(const std::string& text, const std::string& name);
/// True when `text` is a JSON object whose `kind` is kEnvelopeCertificateKind.
bool IsEnvelopeCertificateJson(const std::string& text);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
