#pragma once
/// @file
/// All-or-nothing output: files are written under temporary names in the output
/// folder and renamed into place only by Commit(), so a failed run leaves no
/// partial file behind. In core (it knows no config and no format), so that every layer that
/// writes files can use it: lmi's SDPA writer as well as the subcommands' output folders.

#include <filesystem>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi {

class StagedOutput {
 public:
  /// Creates `dir` (and its parents) if needed. Throws InputError naming the folder
  /// when it cannot be created or written.
  explicit StagedOutput(const std::filesystem::path& dir);
  /// Removes every staged file that was not committed.
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// The temporary path to write the final file `name` (e.g. "summary.json") to.
  std::filesystem::path Stage(const std::string& name);
  /// Writes `text` to the staged file `name`.
  void WriteText(const std::string& name, const std::string& text);
  /// Renames every staged file onto its final name. Throws InputError on failure.
  void Commit();

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // (tmp, final)
  bool committed_ = false;
  /// Folders this object created (deepest first): removed again, when empty, if nothing
  /// is committed, so that a failed run leaves no trace.
  std::vector<std::filesystem::path> created_;
};

/// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace fzlmi

FZLMI_PUBLIC_END
