#include "fzlmi/core/staged_output.hpp"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "fzlmi/core/error.hpp"

namespace fzlmi {
namespace fs = std::filesystem;

namespace {
// Hidden temporary name beside the final one: ".NAME.fzlmi-tmp-PID".
std::string TempName(const std::string& name) {
  std::string s = ".";
  s += name;
  s += ".fzlmi-tmp-";
  s += std::to_string(::getpid());
  return s;
}
}  // namespace

StagedOutput::StagedOutput(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  if (dir_.empty()) throw InputError("output folder: empty path");
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) {
    throw InputError("output folder '" + dir_.string() + "': exists and is not a folder");
  }
  for (fs::path p = dir_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir_, ec);
  if (ec) throw InputError("output folder '" + dir_.string() + "': cannot create it (" + ec.message() + ")");
  if (::access(dir_.c_str(), W_OK | X_OK) != 0) {
    throw InputError("output folder '" + dir_.string() + "': not writable");
  }
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    fs::remove(tmp, ec);
  }
  for (const auto& d : created_) {
    std::error_code ec;
    if (!fs::remove(d, ec)) break;  // not empty (or gone): leave it and its parents
  }
}

fs::path StagedOutput::Stage(const std::string& name) {
  fs::path final_path = dir_ / name;
  fs::path tmp = dir_ / TempName(name);
  staged_.emplace_back(tmp, final_path);
  return tmp;
}

void StagedOutput::WriteText(const std::string& name, const std::string& text) {
  const fs::path tmp = Stage(name);
  std::ofstream out(tmp, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError("output file '" + (dir_ / name).string() + "': write failed");
}

void StagedOutput::Commit() {
  // All or nothing: every member checked first; files already in place moved aside; then
  // every rename, undone (new files removed, old ones restored) if any of them fails.
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    if (!fs::exists(tmp, ec)) {
      throw InputError("output file '" + final_path.string() + "': was staged but never written");
    }
    if (fs::is_directory(final_path, ec)) {
      throw InputError("output file '" + final_path.string() + "': a folder of that name is in the way");
    }
  }
  std::vector<std::pair<fs::path, fs::path>> aside;  // (backup, final) of the files replaced
  std::vector<fs::path> placed;
  auto undo = [&]() {
    std::error_code ec;
    for (const auto& p : placed) fs::remove(p, ec);
    for (const auto& [backup, final_path] : aside) fs::rename(backup, final_path, ec);
  };
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    if (!fs::exists(final_path, ec)) continue;
    const fs::path backup = dir_ / TempName(final_path.filename().string() + ".old");
    fs::rename(final_path, backup, ec);
    if (ec) {
      undo();
      throw InputError("output file '" + final_path.string() + "': cannot replace the existing file (" + ec.message() + ")");
    }
    aside.emplace_back(backup, final_path);
  }
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    fs::rename(tmp, final_path, ec);
    if (ec) {
      undo();
      throw InputError("output file '" + final_path.string() + "': cannot rename into place (" + ec.message() +
                       "); nothing of the set was written");
    }
    placed.push_back(final_path);
  }
  for (const auto& [backup, final_path] : aside) {
    std::error_code ec;
    fs::remove(backup, ec);
  }
  committed_ = true;
}

void WriteFileAtomically(const fs::path& path, const std::string& text) {
  fs::path parent = path.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw InputError("output file '" + path.string() + "': folder '" + parent.string() + "' does not exist");
  }
  const fs::path tmp = parent / TempName(path.filename().string());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw InputError("output file '" + path.string() + "': cannot write");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError("output file '" + path.string() + "': cannot rename into place");
  }
}

}  // namespace fzlmi
