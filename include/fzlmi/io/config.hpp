#pragma once
/// @file
/// Strict YAML configuration reading. Every value read is checked (type, finiteness,
/// range) and every error is one line "FILE:LINE:COL: key 'a.b.c': problem"; keys
/// that no reader consumed are reported by RejectUnknownKeys().
/// yaml-cpp is kept out of this header: users see only ConfigNode.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

namespace internal {
struct ConfigDocument;
struct ConfigNodeImpl;
}  // namespace internal

/// One node of a configuration document (a map, a list or a scalar).
class ConfigNode {
 public:
  ConfigNode(std::shared_ptr<internal::ConfigDocument> doc, std::shared_ptr<internal::ConfigNodeImpl> node,
             std::string path);

  /// The dotted key path of this node ("robot.masses", "fuzzy.inputs[2]"); "" for the root.
  const std::string& path() const { return path_; }
  /// "FILE:LINE:COL" of this node.
  std::string Where() const;
  /// The FILE of Where(): the path the config was loaded from (Config::Load), or the name
  /// given to Config::Parse. Files a config names are relative to its directory.
  const std::string& Source() const;
  /// Throws InputError "WHERE: key 'PATH': message".
  [[noreturn]] void Fail(const std::string& message) const;

  bool IsMap() const;
  bool IsList() const;
  bool IsScalar() const;
  bool Has(const std::string& key) const;

  /// A required child; missing -> InputError "missing required key".
  ConfigNode operator[](const std::string& key) const;
  /// An optional child.
  std::optional<ConfigNode> Find(const std::string& key) const;
  /// The elements of a list node.
  std::vector<ConfigNode> Elements() const;
  /// The keys of a map node, in document order (each one counts as read).
  std::vector<std::string> Keys() const;
  /// Marks `key` and everything under it as read without reading it: for a section of a
  /// shared config that another subcommand reads (and checks) strictly.
  void Skip(const std::string& key) const;

  // Scalars of this node.
  double AsNumber() const;  ///< finite number
  long long AsInteger() const;
  bool AsBool() const;
  std::string AsString() const;
  /// A list of finite numbers; `size` >= 0 demands that length.
  Eigen::VectorXd AsVector(int size = -1) const;
  /// A list of rows; `rows`/`cols` >= 0 demand those sizes.
  Eigen::MatrixXd AsMatrix(int rows = -1, int cols = -1) const;

  // Convenience readers of a child key: required forms throw when missing.
  double Number(const std::string& key) const;
  double Number(const std::string& key, double fallback) const;
  /// Number that must be > 0 (strict) or >= 0 (strict = false).
  double Positive(const std::string& key, bool strict = true) const;
  double Positive(const std::string& key, double fallback, bool strict = true) const;
  long long Integer(const std::string& key) const;
  long long Integer(const std::string& key, long long fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback) const;
  Eigen::VectorXd Vector(const std::string& key, int size = -1) const;
  Eigen::MatrixXd Matrix(const std::string& key, int rows = -1, int cols = -1) const;

 private:
  void MarkRead() const;
  std::shared_ptr<internal::ConfigDocument> doc_;
  std::shared_ptr<internal::ConfigNodeImpl> node_;
  std::string path_;
};

/// A parsed configuration document.
class Config {
 public:
  /// Reads and parses a YAML file. InputError if unreadable or malformed (with line and column).
  static Config Load(const std::string& file);
  /// Parses YAML text; `name` is used in messages in place of a file name.
  static Config Parse(const std::string& text, const std::string& name);

  ConfigNode Root() const;
  /// Throws InputError naming the first key (in document order) that no reader consumed.
  void RejectUnknownKeys() const;
  const std::string& name() const;
  /// A canonical text of the given top-level sections (absent ones are written as null):
  /// JSON with map keys sorted, numbers in the shortest form that reads back the same
  /// double, other scalars as JSON strings. Comments, key order, spacing and the spelling
  /// of numbers (1.0, 1, 1e0) do not change it; any value does. What a certificate's
  /// config digest is taken of (io/digest.hpp).
  std::string CanonicalText(const std::vector<std::string>& sections) const;
  /// Every key path a reader consumed so far, list indices written "[]"
  /// ("fuzzy.inputs[].centres"), sorted: lets a test check docs/config.md against the code.
  std::vector<std::string> KeysRead() const;

 private:
  explicit Config(std::shared_ptr<internal::ConfigDocument> doc);
  std::shared_ptr<internal::ConfigDocument> doc_;
};

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
