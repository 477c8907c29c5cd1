#pragma once
/// @file
/// SDPA sparse format (.dat-s) reading and writing (K. Fujisawa et al., "SDPA (SemiDefinite
/// Programming Algorithm) User's Manual", section "Sparse input data format"; the format of
/// SDPLIB and the input of CSDP, SDPA and DSDP).
///
/// What the reader accepts (and what it rejects, with "FILE:LINE:COL: what" in an InputError):
/// - title/comment lines at the top whose first non-blank character is `"` or `*`; blank
///   lines anywhere;
/// - m, nblocks, the block structure and the cost vector c, read as a stream of numbers in
///   which `,` `{` `}` `(` `)` separate like blanks (SDPA's "{2, 3, -2}" or "(2,3,-2)"); on
///   these header lines a word starting with `=`, `"` or `*` starts a comment to the end of
///   the line ("21 = mDIM");
/// - m >= 1 and nblocks >= 1; a negative block size is a diagonal (LP) block of that size, a
///   zero size is an error;
/// - after c, one entry per line: `matno blkno i j value` (matno 0 is F_0; i, j 1-based);
///   either triangle is accepted and mirrored to the upper one; in a diagonal block only
///   i == j; value finite (NaN, inf and overflow are errors); exact zeros are dropped;
/// - duplicates are REJECTED, not summed: the same (matno, blkno, {i, j}) given twice
///   (including (i, j) and (j, i)) is an error naming both lines, because files that list both
///   triangles of a symmetric matrix would otherwise be silently doubled;
/// - sizes are checked before anything is allocated: m and nblocks cannot exceed what the
///   rest of the file could hold, and the dense storage the blocks would need
///   (sum of b^2 over the matrix blocks) is capped at kMaxDenseEntries.
///
/// Storage: each (block, matno) coefficient is stored densely when at least a quarter of its
/// upper triangle is nonzero (or the block is 1 x 1), as sorted upper-triangle triplets
/// otherwise; diagonal blocks always as triplets with row == col.

#include <filesystem>
#include <string>
#include <string_view>

#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

/// Upper limit on sum over matrix blocks of size^2 accepted by the reader (2.5e8 doubles = 2 GB
/// per dense copy of the block-diagonal matrix): larger problems would exhaust the machine.
inline constexpr double kMaxDenseEntries = 2.5e8;
/// Upper limit on the total size of the diagonal (LP) blocks.
inline constexpr double kMaxDiagonalEntries = 1e8;

/// Parses SDPA sparse text. `name` is used in error messages ("name:LINE:COL: ...").
/// Throws InputError on any malformed input.
SdpProblem ParseSdpa(std::string_view text, const std::string& name);

/// Reads an SDPA sparse file. Throws InputError (naming the file) when it cannot be read or
/// is malformed.
SdpProblem ReadSdpaFile(const std::filesystem::path& path);

/// The SDPA sparse text of `problem`: every number printed with %.17g, so that ParseSdpa gives
/// back exactly the same matrices (nonzero upper-triangle entries, var 0 = F_0 first). A title
/// line `"...` is written first when `title` is not empty (newlines in it are replaced).
/// Throws InputError when the problem is inconsistent (sizes, indices, non-finite values).
std::string FormatSdpa(const SdpProblem& problem, const std::string& title = "");

/// Writes FormatSdpa(problem) to `path` atomically (no partial file on failure).
void WriteSdpaFile(const SdpProblem& problem, const std::filesystem::path& path, const std::string& title = "");

/// Checks that a problem is well formed (c has num_vars entries, blocks have positive sizes,
/// coefficients sorted by var in [0, num_vars] without repeats, dense sizes match, entries in
/// range with row <= col, diagonal blocks only diagonal entries, every value finite).
/// Returns false and sets *why (when not null) to the first problem found.
bool IsWellFormed(const SdpProblem& problem, std::string* why);

/// Adds coefficient `coef` of block `block` into the dense symmetric matrix `out` (size x size,
/// both triangles) scaled by `scale`: out += scale * coef. For diagonal blocks `out` is still
/// size x size (only its diagonal is touched).
void AccumulateCoefficient(const SdpBlock& block, const BlockCoefficient& coef, double scale, Eigen::MatrixXd* out);

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
