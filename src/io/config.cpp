#include "fzlmi/io/config.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "fzlmi/core/error.hpp"

namespace fzlmi::io {
namespace internal {

struct ConfigDocument {
  std::string name;
  YAML::Node root;
  std::set<std::string> read;     // key paths consumed by readers
  std::set<std::string> skipped;  // subtrees another reader owns
};

struct ConfigNodeImpl {
  YAML::Node node;
};

}  // namespace internal

namespace {

std::string MarkString(const std::string& name, const YAML::Mark& mark) {
  if (mark.is_null()) return name;
  return name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string Shorten(const std::string& s) {
  if (s.size() <= 40) return s;
  return s.substr(0, 37) + "...";
}

std::string ChildPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// yaml-cpp gives a plain scalar the tag "?" and a quoted one ("1.5", '3') the tag "!".
constexpr const char* kPlainTag = "?";
constexpr const char* kQuotedTag = "!";

// How a scalar that is not a plain one is shown in a message: the quoted string "1.5", or
// a value tagged !!str.
std::string NotPlain(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  if (tag == kQuotedTag) {
    // Built piece by piece (see the -Wrestrict note in Choice).
    std::string s = "the quoted string \"";
    s += Shorten(n.Scalar());
    s += "\"";
    return s;
  }
  const std::string core = "tag:yaml.org,2002:";
  const std::string shown = tag.compare(0, core.size(), core) == 0 ? "!!" + tag.substr(core.size()) : tag;
  return "a value tagged " + shown;
}

// A number may be written plain or with an explicit !!float / !!int tag, never quoted.
bool NumberTagOk(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  return tag == kPlainTag || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<internal::ConfigDocument> doc,
                       std::shared_ptr<internal::ConfigNodeImpl> node, std::string path)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)) {}

std::string ConfigNode::Where() const { return MarkString(doc_->name, node_->node.Mark()); }

const std::string& ConfigNode::Source() const { return doc_->name; }

void ConfigNode::Fail(const std::string& message) const {
  if (path_.empty()) throw InputError(Where() + ": " + message);
  throw InputError(Where() + ": key '" + path_ + "': " + message);
}

void ConfigNode::MarkRead() const { doc_->read.insert(path_); }

bool ConfigNode::IsMap() const { return node_->node.IsMap(); }
bool ConfigNode::IsList() const { return node_->node.IsSequence(); }
bool ConfigNode::IsScalar() const { return node_->node.IsScalar(); }

bool ConfigNode::Has(const std::string& key) const {
  if (!node_->node.IsMap()) return false;
  for (const auto& kv : node_->node) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return true;
  }
  return false;
}

std::optional<ConfigNode> ConfigNode::Find(const std::string& key) const {
  MarkRead();
  if (!node_->node.IsMap()) {
    if (node_->node.IsNull() && path_.empty()) return std::nullopt;
    Fail("expected a map (key: value pairs)");
  }
  for (const auto& kv : node_->node) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) {
      auto impl = std::make_shared<internal::ConfigNodeImpl>();
      impl->node = kv.second;
      ConfigNode child(doc_, impl, ChildPath(path_, key));
      if (kv.second.IsNull()) child.Fail("has no value");
      child.MarkRead();
      return child;
    }
  }
  return std::nullopt;
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  auto child = Find(key);
  if (!child) {
    const std::string full = ChildPath(path_, key);
    throw InputError(Where() + ": missing required key '" + full + "'");
  }
  return *child;
}

std::vector<ConfigNode> ConfigNode::Elements() const {
  MarkRead();
  if (!node_->node.IsSequence()) Fail("expected a list");
  std::vector<ConfigNode> out;
  std::size_t i = 0;
  for (const auto& e : node_->node) {
    auto impl = std::make_shared<internal::ConfigNodeImpl>();
    impl->node = static_cast<const YAML::Node&>(e);
    out.emplace_back(doc_, impl, path_ + "[" + std::to_string(i++) + "]");
    out.back().MarkRead();
  }
  return out;
}

std::vector<std::string> ConfigNode::Keys() const {
  MarkRead();
  if (!node_->node.IsMap()) Fail("expected a map (key: value pairs)");
  std::vector<std::string> keys;
  for (const auto& kv : node_->node) {
    if (!kv.first.IsScalar()) Fail("has a key that is not a plain string");
    keys.push_back(kv.first.Scalar());
    doc_->read.insert(ChildPath(path_, keys.back()));
  }
  return keys;
}

void ConfigNode::Skip(const std::string& key) const {
  const std::string p = ChildPath(path_, key);
  doc_->read.insert(p);
  doc_->skipped.insert(p);
}

double ConfigNode::AsNumber() const {
  MarkRead();
  if (!node_->node.IsScalar()) Fail("expected a number");
  if (!NumberTagOk(node_->node)) Fail("expected a number, got " + NotPlain(node_->node));
  const std::string s = node_->node.Scalar();
  double v = 0.0;
  try {
    v = node_->node.as<double>();
  } catch (const YAML::Exception&) {
    Fail("expected a number, got '" + Shorten(s) + "'");
  }
  if (!std::isfinite(v)) Fail("must be a finite number, got '" + Shorten(s) + "'");
  return v;
}

long long ConfigNode::AsInteger() const {
  MarkRead();
  if (!node_->node.IsScalar()) Fail("expected an integer");
  if (!NumberTagOk(node_->node)) Fail("expected an integer, got " + NotPlain(node_->node));
  const std::string s = node_->node.Scalar();
  long long v = 0;
  try {
    v = node_->node.as<long long>();
  } catch (const YAML::Exception&) {
    Fail("expected an integer, got '" + Shorten(s) + "'");
  }
  return v;
}

bool ConfigNode::AsBool() const {
  MarkRead();
  if (!node_->node.IsScalar()) Fail("expected true or false");
  const YAML::Node& n = node_->node;
  if (n.Tag() != kPlainTag && n.Tag() != "tag:yaml.org,2002:bool") Fail("expected true or false, got " + NotPlain(n));
  // Only these two spellings: yaml-cpp would also take yes/no, on/off, y/n and their
  // capitalised forms (YAML 1.1), which a typo or a country code (NO) can hit by accident.
  if (n.Scalar() == "true") return true;
  if (n.Scalar() == "false") return false;
  Fail("expected true or false, got '" + Shorten(n.Scalar()) + "'");
}

std::string ConfigNode::AsString() const {
  MarkRead();
  if (!node_->node.IsScalar()) Fail("expected a string");
  return node_->node.Scalar();
}

Eigen::VectorXd ConfigNode::AsVector(int size) const {
  MarkRead();
  if (!node_->node.IsSequence()) {
    Fail(size >= 0 ? "expected a list of " + std::to_string(size) + " numbers" : "expected a list of numbers");
  }
  const auto elems = Elements();
  if (size >= 0 && static_cast<int>(elems.size()) != size) {
    Fail("expected " + std::to_string(size) + " numbers, got " + std::to_string(elems.size()));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(elems.size()));
  for (std::size_t i = 0; i < elems.size(); ++i) v(static_cast<Eigen::Index>(i)) = elems[i].AsNumber();
  return v;
}

Eigen::MatrixXd ConfigNode::AsMatrix(int rows, int cols) const {
  MarkRead();
  if (!node_->node.IsSequence()) Fail("expected a matrix (a list of rows)");
  const auto row_nodes = Elements();
  if (rows >= 0 && static_cast<int>(row_nodes.size()) != rows) {
    Fail("expected " + std::to_string(rows) + " rows, got " + std::to_string(row_nodes.size()));
  }
  if (row_nodes.empty()) Fail("expected a non-empty matrix");
  const int c = cols >= 0 ? cols : static_cast<int>(row_nodes[0].Elements().size());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(row_nodes.size()), c);
  for (std::size_t i = 0; i < row_nodes.size(); ++i) {
    m.row(static_cast<Eigen::Index>(i)) = row_nodes[i].AsVector(c).transpose();
  }
  return m;
}

double ConfigNode::Number(const std::string& key) const { return (*this)[key].AsNumber(); }
double ConfigNode::Number(const std::string& key, double fallback) const {
  auto c = Find(key);
  return c ? c->AsNumber() : fallback;
}

double ConfigNode::Positive(const std::string& key, bool strict) const {
  const ConfigNode c = (*this)[key];
  const double v = c.AsNumber();
  if (strict ? !(v > 0.0) : !(v >= 0.0)) c.Fail(strict ? "must be > 0" : "must be >= 0");
  return v;
}
double ConfigNode::Positive(const std::string& key, double fallback, bool strict) const {
  if (!Find(key)) return fallback;
  return Positive(key, strict);
}

long long ConfigNode::Integer(const std::string& key) const { return (*this)[key].AsInteger(); }
long long ConfigNode::Integer(const std::string& key, long long fallback) const {
  auto c = Find(key);
  return c ? c->AsInteger() : fallback;
}

bool ConfigNode::Bool(const std::string& key, bool fallback) const {
  auto c = Find(key);
  return c ? c->AsBool() : fallback;
}

std::string ConfigNode::String(const std::string& key) const { return (*this)[key].AsString(); }
std::string ConfigNode::String(const std::string& key, const std::string& fallback) const {
  auto c = Find(key);
  return c ? c->AsString() : fallback;
}

namespace {
std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}
}  // namespace

std::string ConfigNode::Choice(const std::string& key, const std::vector<std::string>& choices) const {
  const ConfigNode c = (*this)[key];
  const std::string v = c.AsString();
  for (const auto& ch : choices) {
    if (v == ch) return v;
  }
  // Appended piece by piece: GCC 12 reports a false -Wrestrict on "'" + std::string&& once
  // the function may be inlined (-fno-semantic-interposition).
  std::string why = "'";
  why += Shorten(v);
  why += "' is not one of: ";
  why += Join(choices);
  c.Fail(why);
}
std::string ConfigNode::Choice(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& fallback) const {
  if (!Find(key)) return fallback;
  return Choice(key, choices);
}

Eigen::VectorXd ConfigNode::Vector(const std::string& key, int size) const { return (*this)[key].AsVector(size); }
Eigen::MatrixXd ConfigNode::Matrix(const std::string& key, int rows, int cols) const {
  return (*this)[key].AsMatrix(rows, cols);
}

Config::Config(std::shared_ptr<internal::ConfigDocument> doc) : doc_(std::move(doc)) {}

namespace {

// Stops the event pass at the start of a second document, with the mark of its '---'.
struct SecondDocument {
  YAML::Mark mark;
};

// An event handler that only watches document starts (no node is built).
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) throw SecondDocument{mark};
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  int documents_ = 0;
};

}  // namespace

Config Config::Parse(const std::string& text, const std::string& name) {
  auto doc = std::make_shared<internal::ConfigDocument>();
  doc->name = name;
  try {
    doc->root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own text for this is "bad file".
    throw InputError(MarkString(name, e.mark) + ": nested " + std::to_string(e.depth()) +
                     " levels deep or more (a config is a few levels deep)");
  } catch (const YAML::Exception& e) {
    throw InputError(MarkString(name, e.mark) + ": malformed YAML: " + e.msg);
  }
  // YAML::Load reads the first document only and ignores the rest: a config is exactly one
  // document, so any second one (even an empty one after a lone '---') is an error at its
  // '---' line rather than silently dropped settings.
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (parser.HandleNextDocument(counter)) {
    }
  } catch (const SecondDocument& second) {
    throw InputError(MarkString(name, second.mark) +
                     ": a second YAML document starts here (a config file holds one YAML document)");
  } catch (const YAML::Exception& e) {
    throw InputError(MarkString(name, e.mark) + ": malformed YAML: " + e.msg);
  }
  if (!doc->root.IsMap()) {
    throw InputError(name + ": expected a YAML map of keys at the top level");
  }
  // One walk over the document:
  // - aliases can make a small file expand exponentially ("billion laughs"): bound the
  //   expanded size before any reader walks it;
  // - a key written twice in one map is an error: yaml-cpp keeps both pairs and a reader
  //   would see only the first, so the second would be silently ignored.
  // - an alias inside its own anchor's node makes the graph a cycle: bound the depth, so
  //   that the walk (and every reader after it) ends with an error, not a stack overflow.
  constexpr long kMaxNodes = 1000000;
  constexpr int kMaxDepth = 200;
  long count = 0;
  std::function<void(const YAML::Node&, const std::string&, int)> walk = [&](const YAML::Node& n,
                                                                             const std::string& path, int depth) {
    if (++count > kMaxNodes) {
      throw InputError(MarkString(name, n.Mark()) + ": config too large (more than " + std::to_string(kMaxNodes) +
                       " values once aliases are expanded)");
    }
    if (depth > kMaxDepth) {
      throw InputError(MarkString(name, n.Mark()) + ": nested more than " + std::to_string(kMaxDepth) +
                       " levels deep (an alias inside its own anchor?)");
    }
    if (n.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : n) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
        const std::string p = ChildPath(path, key);
        if (kv.first.IsScalar()) {
          const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
          if (!fresh) {
            throw InputError(MarkString(name, kv.first.Mark()) + ": key '" + p + "' is written twice (first at line " +
                             std::to_string(it->second.line + 1) + ")");
          }
        }
        walk(kv.second, p, depth + 1);
      }
    } else if (n.IsSequence()) {
      std::size_t i = 0;
      for (const auto& e : n) walk(static_cast<const YAML::Node&>(e), path + "[" + std::to_string(i++) + "]", depth + 1);
    }
  };
  walk(doc->root, "", 0);
  return Config(doc);
}

Config Config::Load(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(file + ": is a folder, not a config file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(file + ": cannot read the file");
  return Parse(ss.str(), file);
}

ConfigNode Config::Root() const {
  auto impl = std::make_shared<internal::ConfigNodeImpl>();
  impl->node = doc_->root;
  return ConfigNode(doc_, impl, "");
}

const std::string& Config::name() const { return doc_->name; }

std::vector<std::string> Config::KeysRead() const {
  std::set<std::string> keys;
  for (const std::string& p : doc_->read) {
    if (p.empty()) continue;
    std::string k;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i] == '[') {
        k += "[]";
        while (i < p.size() && p[i] != ']') ++i;
      } else {
        k += p[i];
      }
    }
    // A bare list element ("a.b[]") is its list's key.
    while (k.size() >= 2 && k.compare(k.size() - 2, 2, "[]") == 0) k.resize(k.size() - 2);
    keys.insert(k);
  }
  return {keys.begin(), keys.end()};
}

namespace {

void JsonString(const std::string& text, std::string* out) {
  static const char* hex = "0123456789abcdef";
  out->push_back('"');
  for (const unsigned char ch : text) {
    if (ch == '"' || ch == '\\') {
      out->push_back('\\');
      out->push_back(static_cast<char>(ch));
    } else if (ch < 0x20) {
      *out += "\\u00";
      out->push_back(hex[ch >> 4]);
      out->push_back(hex[ch & 15]);
    } else {
      out->push_back(static_cast<char>(ch));
    }
  }
  out->push_back('"');
}

void Canonical(const YAML::Node& n, std::string* out) {
  if (n.IsMap()) {
    // Sort indices, never the nodes: assigning a YAML::Node assigns the node it refers to.
    std::vector<std::string> keys;
    std::vector<YAML::Node> values;
    for (const auto& e : n) {
      keys.push_back(e.first.IsScalar() ? e.first.Scalar() : "?");
      values.push_back(e.second);
    }
    std::vector<size_t> order(keys.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return keys[a] < keys[b]; });
    out->push_back('{');
    for (size_t i = 0; i < order.size(); ++i) {
      if (i) out->push_back(',');
      JsonString(keys[order[i]], out);
      out->push_back(':');
      Canonical(values[order[i]], out);
    }
    out->push_back('}');
  } else if (n.IsSequence()) {
    out->push_back('[');
    bool first = true;
    for (const auto& e : n) {
      if (!first) out->push_back(',');
      first = false;
      Canonical(static_cast<const YAML::Node&>(e), out);
    }
    out->push_back(']');
  } else if (n.IsScalar()) {
    const std::string& t = n.Scalar();
    // A plain (unquoted) scalar that reads whole as a finite number is a number.
    char* end = nullptr;
    errno = 0;
    const double v = n.Tag() != "!" && !t.empty() ? std::strtod(t.c_str(), &end) : 0.0;
    if (end && *end == '\0' && errno == 0 && std::isfinite(v) && !t.empty()) {
      char buf[64];
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      out->append(buf, r.ptr);
    } else {
      JsonString(t, out);
    }
  } else {
    *out += "null";
  }
}

}  // namespace

std::string Config::CanonicalText(const std::vector<std::string>& sections) const {
  std::vector<std::string> keys = sections;
  std::sort(keys.begin(), keys.end());
  std::string out = "{";
  for (size_t i = 0; i < keys.size(); ++i) {
    if (i) out.push_back(',');
    JsonString(keys[i], &out);
    out.push_back(':');
    const YAML::Node& root = doc_->root;
    const YAML::Node child = root[keys[i]];
    if (child.IsDefined()) Canonical(child, &out);
    else out += "null";
  }
  out.push_back('}');
  return out;
}

void Config::RejectUnknownKeys() const {
  // For tests/app/config_doc_test.cpp: record which keys the subcommand read, so that
  // docs/config.md is checked against the code.
  if (const char* out = std::getenv("FZLMI_CONFIG_KEYS_OUT"); out != nullptr && *out != '\0') {
    std::ofstream keys(out, std::ios::app);
    for (const auto& k : KeysRead()) keys << k << "\n";
  }
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                        const std::string& path) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
        const std::string p = ChildPath(path, key);
        if (!doc_->read.count(p)) {
          throw InputError(MarkString(doc_->name, kv.first.Mark()) + ": unknown key '" + p + "'");
        }
        if (!doc_->skipped.count(p)) walk(kv.second, p);
      }
    } else if (n.IsSequence()) {
      std::size_t i = 0;
      for (const auto& e : n) {
        walk(static_cast<const YAML::Node&>(e), path + "[" + std::to_string(i++) + "]");
      }
    }
  };
  walk(doc_->root, "");
}

}  // namespace fzlmi::io
