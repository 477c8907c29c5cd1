#pragma once
/// @file
/// What `fzlmi certify`, `fzlmi check` and `fzlmi verify` read from a config for the
/// envelope conditions (`ob_envelope`, `sf_envelope`): the envelope, the controller bounds
/// (gains, f_M, per-joint g_m,i, g_M,i, the fuzzy basis's normalisation) and the options
/// of the `certify` section. One reader, so that every command builds the same problem.

#include <optional>
#include <string>
#include <vector>

#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/design/envelope_fits.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Flags that override the config ("" / empty: the config's).
struct EnvelopeOverrides {
  std::string condition;
  std::optional<double> scale;
  bool no_margins = false;
  bool no_fits = false;  ///< skip the approximation fits (certify --no-fits)
};

struct EnvelopeSetup {
  OperatingEnvelope envelope;
  ControllerBounds controller;
  EnvelopeCertifyOptions options;
  /// The controller's fuzzy rule bases (what the approximation fits fit) and the fits'
  /// options (certify.fits); `fits` false: not computed (certify.fits.enabled, --no-fits).
  fuzzy::FuzzyRuleBases bases;
  EnvelopeFitOptions fit_options;
  bool fits = true;
  /// Values the config gives for the scaled-set conditions (certify.q0, certify.omega0),
  /// compared with what the envelope gives: reported, never used.
  std::vector<std::string> notes;
};

/// The condition `fzlmi certify` runs for this config and flags: the flag, else
/// certify.condition, else ob_envelope when the config has an envelope section, else obd.
std::string ResolveCondition(const io::ConfigNode& root, const std::string& flag);

/// Reads robot, fuzzy, controller, envelope and certify (the caller skips the others and
/// calls RejectUnknownKeys). InputError naming the key on bad input.
EnvelopeSetup ReadEnvelopeSetup(const io::ConfigNode& root, const EnvelopeOverrides& flags);

/// The approximation fits of the setup's controller over its envelope (FitOverEnvelope),
/// into cert->fits, their findings appended to cert->findings; nothing when setup.fits is
/// false. The one step certify and check share.
void AddApproximationFits(const EnvelopeSetup& setup, EnvelopeCertificate* cert);

/// The sections a certificate's config digest covers.
const std::vector<std::string>& CertifiedSections();

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
