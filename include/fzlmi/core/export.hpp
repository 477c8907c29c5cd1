#pragma once
/// @file
/// Which symbols the shared library exports. It is built with hidden visibility (CMake's
/// CXX_VISIBILITY_PRESET hidden, VISIBILITY_INLINES_HIDDEN): a symbol is exported only when
/// a public header (include/fzlmi/...) declares it, between FZLMI_PUBLIC_BEGIN and
/// FZLMI_PUBLIC_END, which every public header puts around its declarations (after its
/// includes, so that no third-party header is affected). The private headers under src/ do
/// not: their symbols stay inside the library (and in the static fzlmi_internal that the
/// tests link). A region rather than a macro on each declaration (Ceres's CERES_EXPORT) so
/// that no public function can be forgotten; FZLMI_EXPORT marks a single declaration. An
/// explicit instantiation of a public template takes the visibility in force where it is
/// written, so a .cpp puts those between FZLMI_PUBLIC_BEGIN and FZLMI_PUBLIC_END too.
/// tests/package/exports_test.cmake checks the exported set.

#if defined(__GNUC__) || defined(__clang__)
#define FZLMI_EXPORT __attribute__((visibility("default")))
#define FZLMI_PUBLIC_BEGIN _Pragma("GCC visibility push(default)")
#define FZLMI_PUBLIC_END _Pragma("GCC visibility pop")
#else
#define FZLMI_EXPORT
#define FZLMI_PUBLIC_BEGIN
#define FZLMI_PUBLIC_END
#endif
