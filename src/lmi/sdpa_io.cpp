// SDPA sparse format reading and writing (see fzlmi/lmi/sdpa_io.hpp for what is accepted).
#include "fzlmi/lmi/sdpa_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <system_error>
#include <vector>

#include "fzlmi/core/error.hpp"
#include "fzlmi/core/staged_output.hpp"

namespace fzlmi::lmi {
namespace {

bool IsSeparator(char ch) {
  return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\f' || ch == '\v' || ch == ',' || ch == '{' || ch == '}' ||
         ch == '(' || ch == ')';
}

struct Token {
  std::string_view text;
  int line = 0;  // 1-based
  int col = 0;   // 1-based
};

/// Splits one line into tokens (separators as in SDPA: blanks , { } ( )).
void Tokenize(std::string_view line, int line_no, std::vector<Token>* out) {
  out->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSeparator(line[i])) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && !IsSeparator(line[j])) ++j;
    out->push_back({line.substr(i, j - i), line_no, static_cast<int>(i) + 1});
    i = j;
  }
}

bool StartsComment(std::string_view tok) { return !tok.empty() && (tok[0] == '=' || tok[0] == '"' || tok[0] == '*'); }

std::string Approx(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string Shown(std::string_view tok) {
  std::string s(tok.substr(0, 40));
  if (tok.size() > 40) s += "...";
  return s;
}

struct RawEntry {
  int block = 0;
  int var = 0;
  int row = 0;  // 0-based, row <= col
  int col = 0;
  double value = 0.0;
  int line = 0;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  SdpProblem Parse();

 private:
  [[noreturn]] void Fail(int line, int col, const std::string& what) const {
    throw InputError(name_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
  }
  [[noreturn]] void Fail(const Token& t, const std::string& what) const { Fail(t.line, t.col, what); }
  [[noreturn]] void FailEof(const std::string& what) const {
    // Point just after the last thing read (or at 1:1 in an empty file).
    Fail(last_line_, last_col_, "unexpected end of file: " + what);
  }

  /// Advances to the next line; false at end of text.
  bool NextLine() {
    if (pos_ > text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line_ = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_no_;
    return true;
  }
  size_t RemainingChars() const { return pos_ >= text_.size() ? 0 : text_.size() - pos_; }

  /// Next number token of the header (m, nblocks, block sizes, c).
  Token NextHeaderToken(const std::string& what) {
    while (tok_index_ >= toks_.size()) {
      if (!NextLine()) FailEof("expected " + what);
      if (!seen_number_) {
        size_t k = line_.find_first_not_of(" \t\r\f\v");
        if (k != std::string_view::npos && (line_[k] == '"' || line_[k] == '*')) continue;  // title line
      }
      Tokenize(line_, line_no_, &toks_);
      tok_index_ = 0;
      // A comment word ends the line.
      for (size_t k = 0; k < toks_.size(); ++k) {
        if (StartsComment(toks_[k].text)) {
          toks_.resize(k);
          break;
        }
      }
    }
    seen_number_ = true;
    const Token& t = toks_[tok_index_++];
    last_line_ = t.line;
    last_col_ = t.col + static_cast<int>(t.text.size());
    return t;
  }

  long long ParseInteger(const Token& t, const std::string& what) const {
    long long v = 0;
    std::string_view s = t.text;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) Fail(t, what + ": integer '" + Shown(t.text) + "' out of range");
    if (ec != std::errc() || p != s.data() + s.size() || s.empty()) {
      Fail(t, what + ": expected an integer, found '" + Shown(t.text) + "'");
    }
    return v;
  }

  double ParseReal(const Token& t, const std::string& what) const {
    // A copy on the stack (numbers are short): strip a leading '+', map Fortran 'D' exponents.
    char local[64];
    std::string heap;
    char* buf = local;
    size_t n = t.text.size();
    if (n >= sizeof local) {
      heap.assign(t.text);
      buf = heap.data();
    } else {
      std::memcpy(local, t.text.data(), n);
    }
    char* first = buf;
    if (n > 0 && first[0] == '+') {
      ++first;
      --n;
    }
    for (size_t k = 0; k < n; ++k) {
      if (first[k] == 'D' || first[k] == 'd') first[k] = 'e';  // Fortran exponent (1.0D+00)
    }
    double v = 0.0;
    auto [p, ec] = std::from_chars(first, first + n, v);
    if (ec == std::errc::result_out_of_range) Fail(t, what + ": number '" + Shown(t.text) + "' overflows a double");
    if (ec != std::errc() || p != first + n || n == 0) {
      Fail(t, what + ": expected a number, found '" + Shown(t.text) + "'");
    }
    if (!std::isfinite(v)) Fail(t, what + ": '" + Shown(t.text) + "' is not finite");
    return v;
  }

  /// The fast path for one entry line: true when the line is blank (e->block = -1) or a
  /// well-formed entry whose indices are all in range (*e filled but for the line); false
  /// when the general path must read it (it then reads it the same, or fails).
  static bool FastEntry(std::string_view line, long long m, const SdpProblem& prob, RawEntry* e) {
    const char* p = line.data();
    const char* end = p + line.size();
    auto blank = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; };
    while (p < end && blank(*p)) ++p;
    if (p == end) {
      e->block = -1;
      return true;
    }
    long long v[4];
    for (long long& x : v) {
      auto [q, ec] = std::from_chars(p, end, x);
      if (ec != std::errc() || q == end || !blank(*q)) return false;
      p = q;
      while (p < end && blank(*p)) ++p;
    }
    double val = 0.0;
    auto [q, ec] = std::from_chars(p, end, val);
    if (ec != std::errc() || q == p) return false;
    p = q;
    while (p < end && blank(*p)) ++p;
    if (p != end || !std::isfinite(val)) return false;
    if (v[0] < 0 || v[0] > m || v[1] < 1 || v[1] > static_cast<long long>(prob.blocks.size())) return false;
    const SdpBlock& b = prob.blocks[static_cast<size_t>(v[1] - 1)];
    if (v[2] < 1 || v[2] > b.size || v[3] < 1 || v[3] > b.size || (b.diagonal && v[2] != v[3])) return false;
    e->block = static_cast<int>(v[1] - 1);
    e->var = static_cast<int>(v[0]);
    e->row = static_cast<int>(std::min(v[2], v[3]) - 1);
    e->col = static_cast<int>(std::max(v[2], v[3]) - 1);
    e->value = val;
    return true;
  }

  std::string_view text_;
  std::string name_;
  size_t pos_ = 0;
  int line_no_ = 0;
  std::string_view line_;
  std::vector<Token> toks_;
  size_t tok_index_ = 0;
  bool seen_number_ = false;
  int last_line_ = 1;
  int last_col_ = 1;
};


SdpProblem Parser::Parse() {
  SdpProblem prob;
  // m
  Token tm = NextHeaderToken("the number of variables m");
  long long m = ParseInteger(tm, "number of variables m");
  if (m <= 0) Fail(tm, "number of variables m must be >= 1, found " + std::to_string(m));
  // c alone needs m numbers of at least one character and one separator each.
  if (static_cast<double>(m) > static_cast<double>(RemainingChars()) / 2.0 + 1.0 || m > std::numeric_limits<int>::max() / 2) {
    Fail(tm, "number of variables m = " + std::to_string(m) + " is more than the file can hold");
  }
  // nblocks
  Token tb = NextHeaderToken("the number of blocks");
  long long nb = ParseInteger(tb, "number of blocks");
  if (nb <= 0) Fail(tb, "number of blocks must be >= 1, found " + std::to_string(nb));
  if (static_cast<double>(nb) > static_cast<double>(RemainingChars()) / 2.0 + 1.0 || nb > std::numeric_limits<int>::max() / 2) {
    Fail(tb, "number of blocks " + std::to_string(nb) + " is more than the file can hold");
  }
  prob.num_vars = static_cast<int>(m);
  prob.blocks.resize(static_cast<size_t>(nb));
  double dense_total = 0.0;
  double diag_total = 0.0;
  for (long long k = 0; k < nb; ++k) {
    Token t = NextHeaderToken("the size of block " + std::to_string(k + 1) + " of " + std::to_string(nb));
    long long s = ParseInteger(t, "size of block " + std::to_string(k + 1));
    if (s == 0) Fail(t, "size of block " + std::to_string(k + 1) + " is zero");
    const double a = std::fabs(static_cast<double>(s));
    if (s > 0) {
      dense_total += a * a;
      if (a > 1e6 || dense_total > kMaxDenseEntries) {
        Fail(t, "block sizes too large: the matrix blocks would need " + Approx(dense_total) +
                    " dense entries (limit " + Approx(kMaxDenseEntries) + ")");
      }
    } else {
      diag_total += a;
      if (diag_total > kMaxDiagonalEntries) {
        Fail(t, "diagonal block sizes too large: total " + Approx(diag_total) + " (limit " +
                    Approx(kMaxDiagonalEntries) + ")");
      }
    }
    prob.blocks[static_cast<size_t>(k)].size = static_cast<int>(a);
    prob.blocks[static_cast<size_t>(k)].diagonal = s < 0;
  }
  prob.c.resize(prob.num_vars);
  for (int i = 0; i < prob.num_vars; ++i) {
    Token t = NextHeaderToken("c[" + std::to_string(i + 1) + "] of the cost vector (m = " + std::to_string(m) + ")");
    prob.c[i] = ParseReal(t, "cost vector c[" + std::to_string(i + 1) + "]");
  }
  // Whatever else is on the line of c's last number must be a comment.
  if (tok_index_ < toks_.size()) {
    Fail(toks_[tok_index_], "unexpected '" + Shown(toks_[tok_index_].text) + "' after the " + std::to_string(m) +
                                " entries of the cost vector c");
  }

  // Entries. Each line is read by a fast path (std::from_chars over the buffer, no tokens);
  // a line it does not take as it stands (a '+' sign, a Fortran 'D' exponent, a separator
  // other than a blank or tab, anything malformed) goes to the general path below, which
  // reads it or names what is wrong, line and column.
  std::vector<RawEntry> raw;
  raw.reserve(static_cast<size_t>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(std::min(pos_, text_.size())),
                                             text_.end(), '\n')) + 1);
  std::vector<Token> toks;
  while (NextLine()) {
    RawEntry e;
    if (FastEntry(line_, m, prob, &e)) {
      if (e.block >= 0) {
        e.line = line_no_;
        raw.push_back(e);
      }
      continue;
    }
    Tokenize(line_, line_no_, &toks);
    if (toks.empty()) continue;
    if (toks.size() != 5) {
      const Token& t = toks.size() > 5 ? toks[5] : toks.back();
      Fail(t, "expected 5 numbers 'matno blkno i j value' on an entry line, found " + std::to_string(toks.size()));
    }
    long long var = ParseInteger(toks[0], "matrix number");
    if (var < 0 || var > m) {
      Fail(toks[0], "matrix number " + std::to_string(var) + " out of range [0, " + std::to_string(m) + "]");
    }
    long long blk = ParseInteger(toks[1], "block number");
    if (blk < 1 || blk > nb) {
      Fail(toks[1], "block number " + std::to_string(blk) + " out of range [1, " + std::to_string(nb) + "]");
    }
    const SdpBlock& b = prob.blocks[static_cast<size_t>(blk - 1)];
    long long i = ParseInteger(toks[2], "row index i");
    if (i < 1 || i > b.size) {
      Fail(toks[2], "row index " + std::to_string(i) + " out of range [1, " + std::to_string(b.size) + "] of block " +
                        std::to_string(blk));
    }
    long long j = ParseInteger(toks[3], "column index j");
    if (j < 1 || j > b.size) {
      Fail(toks[3], "column index " + std::to_string(j) + " out of range [1, " + std::to_string(b.size) +
                        "] of block " + std::to_string(blk));
    }
    if (b.diagonal && i != j) {
      Fail(toks[2], "off-diagonal entry (" + std::to_string(i) + ", " + std::to_string(j) + ") in diagonal block " +
                        std::to_string(blk));
    }
    double v = ParseReal(toks[4], "value");
    e.block = static_cast<int>(blk - 1);
    e.var = static_cast<int>(var);
    e.row = static_cast<int>(std::min(i, j) - 1);
    e.col = static_cast<int>(std::max(i, j) - 1);
    e.value = v;
    e.line = line_no_;
    raw.push_back(e);
  }

  // Group by block (a stable counting sort of indices), then order each block's entries by
  // (var, row, col), the line number breaking ties so that a duplicate is reported at its
  // second occurrence. Files written by matrix number (SDPA's and fzlmi's writers) are in
  // that order already within a block, and then nothing is sorted.
  std::vector<std::uint32_t> order(raw.size());
  std::vector<size_t> start(prob.blocks.size() + 1, 0);
  {
    for (const RawEntry& e : raw) ++start[static_cast<size_t>(e.block) + 1];
    for (size_t b = 0; b < prob.blocks.size(); ++b) start[b + 1] += start[b];
    std::vector<size_t> fill(start.begin(), start.end() - 1);
    for (size_t q = 0; q < raw.size(); ++q) order[fill[static_cast<size_t>(raw[q].block)]++] = static_cast<std::uint32_t>(q);
    auto less = [&](std::uint32_t x, std::uint32_t y) {
      const RawEntry& a = raw[x];
      const RawEntry& c = raw[y];
      if (a.var != c.var) return a.var < c.var;
      if (a.row != c.row) return a.row < c.row;
      if (a.col != c.col) return a.col < c.col;
      return a.line < c.line;
    };
    for (size_t b = 0; b < prob.blocks.size(); ++b) {
      auto first = order.begin() + static_cast<std::ptrdiff_t>(start[b]);
      auto last = order.begin() + static_cast<std::ptrdiff_t>(start[b + 1]);
      if (!std::is_sorted(first, last, less)) std::sort(first, last, less);
    }
  }
  for (size_t k = 1; k < order.size(); ++k) {
    const RawEntry& a = raw[order[k - 1]];
    const RawEntry& e = raw[order[k]];
    if (a.block == e.block && a.var == e.var && a.row == e.row && a.col == e.col) {
      Fail(e.line, 1,
           "duplicate entry: matrix " + std::to_string(e.var) + ", block " + std::to_string(e.block + 1) + ", (" +
               std::to_string(e.row + 1) + ", " + std::to_string(e.col + 1) + ") was already given at line " +
               std::to_string(a.line) + " (duplicates are rejected, not summed; either triangle counts)");
    }
  }
  size_t k = 0;
  auto at = [&](size_t q) -> const RawEntry& { return raw[order[q]]; };
  while (k < order.size()) {
    size_t end = k;
    while (end < order.size() && at(end).block == at(k).block && at(end).var == at(k).var) ++end;
    SdpBlock& b = prob.blocks[static_cast<size_t>(at(k).block)];
    if (b.coefficients.empty()) {
      // Distinct matrix numbers in this block: the coefficients it will hold.
      size_t distinct = 0;
      const size_t bb = static_cast<size_t>(at(k).block);
      for (size_t q = start[bb]; q < start[bb + 1]; ++q) distinct += (q == start[bb] || at(q).var != at(q - 1).var) ? 1 : 0;
      b.coefficients.reserve(distinct);
    }
    BlockCoefficient coef;
    coef.var = at(k).var;
    size_t nnz = 0;
    for (size_t q = k; q < end; ++q) nnz += at(q).value != 0.0 ? 1 : 0;
    if (nnz > 0) {
      const double upper = 0.5 * static_cast<double>(b.size) * (b.size + 1);
      const bool dense = !b.diagonal && (b.size == 1 || 4.0 * static_cast<double>(nnz) >= upper);
      if (dense) {
        coef.dense = Eigen::MatrixXd::Zero(b.size, b.size);
        for (size_t q = k; q < end; ++q) {
          coef.dense(at(q).row, at(q).col) = at(q).value;
          coef.dense(at(q).col, at(q).row) = at(q).value;
        }
      } else {
        coef.entries.reserve(nnz);
        for (size_t q = k; q < end; ++q) {
          if (at(q).value != 0.0) coef.entries.push_back({at(q).row, at(q).col, at(q).value});
        }
      }
      b.coefficients.push_back(std::move(coef));
    }
    k = end;
  }
  return prob;
}

/// %.17g, via std::to_chars (the same text as printf in the C locale, without its cost).
void AppendNum(std::string* out, double v) {
  char buf[40];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  if (ec != std::errc()) {
    const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
    out->append(buf, static_cast<size_t>(n));
    return;
  }
  out->append(buf, p);
}

void AppendInt(std::string* out, long long v) {
  char buf[24];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  out->append(buf, p);
}

}  // namespace

SdpProblem ParseSdpa(std::string_view text, const std::string& name) {
  Parser p(text, name);
  return p.Parse();
}

SdpProblem ReadSdpaFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    const bool exists = std::filesystem::exists(path, ec);
    const bool dir = exists && std::filesystem::is_directory(path, ec);
    throw InputError(path.string() + (dir ? ": is a directory" : exists ? ": not a regular file" : ": no such file") +
                     " (an SDPA sparse .dat-s file was expected)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open");
  // One read into an uninitialised buffer of the file's size (no stream-to-string copies,
  // no zero-filling of tens of megabytes).
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size < (std::uintmax_t(1) << 40)) {
    std::unique_ptr<char[]> buf(new char[static_cast<size_t>(size) + 1]);
    in.read(buf.get(), static_cast<std::streamsize>(size));
    if (in.bad()) throw InputError(path.string() + ": cannot read");
    const size_t got = static_cast<size_t>(in.gcount());
    if (got == size && in.peek() == std::char_traits<char>::eof() && !in.bad()) {
      return ParseSdpa(std::string_view(buf.get(), got), path.string());
    }
    in.clear();
    in.seekg(0);
  }
  // The size was not known or the file changed under us: read it as a stream.
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read");
  const std::string text = ss.str();
  return ParseSdpa(text, path.string());
}

bool IsWellFormed(const SdpProblem& p, std::string* why) {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (p.num_vars < 1) return fail("num_vars must be >= 1");
  if (p.c.size() != p.num_vars) return fail("c has " + std::to_string(p.c.size()) + " entries, num_vars is " +
                                            std::to_string(p.num_vars));
  if (!p.c.allFinite()) return fail("c has a non-finite entry");
  if (p.blocks.empty()) return fail("no blocks");
  for (size_t k = 0; k < p.blocks.size(); ++k) {
    const SdpBlock& b = p.blocks[k];
    const std::string bn = "block " + std::to_string(k + 1);
    if (b.size < 1) return fail(bn + ": size must be >= 1");
    int last = -1;
    for (const BlockCoefficient& c : b.coefficients) {
      if (c.var < 0 || c.var > p.num_vars) return fail(bn + ": coefficient of var " + std::to_string(c.var) + " out of range");
      if (c.var <= last) return fail(bn + ": coefficients not sorted by var or var repeated");
      last = c.var;
      if (c.IsDense()) {
        const bool vec = b.diagonal && c.dense.rows() == b.size && c.dense.cols() == 1;
        if (!vec && (c.dense.rows() != b.size || c.dense.cols() != b.size)) {
          return fail(bn + ": dense coefficient of var " + std::to_string(c.var) + " has the wrong size");
        }
        if (!c.dense.allFinite()) return fail(bn + ": non-finite value in var " + std::to_string(c.var));
        if (!vec) {
          for (int i = 0; i < b.size; ++i) {
            for (int j = i + 1; j < b.size; ++j) {
              if (c.dense(i, j) != c.dense(j, i)) return fail(bn + ": dense coefficient of var " + std::to_string(c.var) + " is not symmetric");
              if (b.diagonal && c.dense(i, j) != 0.0) return fail(bn + ": off-diagonal value in a diagonal block");
            }
          }
        }
      } else {
        for (const SymEntry& e : c.entries) {
          if (e.row < 0 || e.col < e.row || e.col >= b.size) return fail(bn + ": entry index out of range or below the diagonal");
          if (b.diagonal && e.row != e.col) return fail(bn + ": off-diagonal entry in a diagonal block");
          if (!std::isfinite(e.value)) return fail(bn + ": non-finite value in var " + std::to_string(c.var));
        }
      }
    }
  }
  return true;
}

std::string FormatSdpa(const SdpProblem& p, const std::string& title) {
  std::string why;
  if (!IsWellFormed(p, &why)) throw InputError("cannot write SDPA file: " + why);
  std::string out;
  if (!title.empty()) {
    std::string t = title;
    std::replace(t.begin(), t.end(), '\n', ' ');
    out += "\"" + t + "\n";
  }
  out += std::to_string(p.num_vars) + " = mDIM\n";
  out += std::to_string(p.blocks.size()) + " = nBLOCK\n";
  for (size_t k = 0; k < p.blocks.size(); ++k) {
    if (k) out += ' ';
    out += std::to_string(p.blocks[k].diagonal ? -p.blocks[k].size : p.blocks[k].size);
  }
  out += " = bLOCKsTRUCT\n";
  for (int i = 0; i < p.num_vars; ++i) {
    if (i) out += ' ';
    AppendNum(&out, p.c[i]);
  }
  out += '\n';
  // Entries ordered by var, then block, then (row, col).
  struct Ref {
    int var;
    int block;
    const BlockCoefficient* coef;
  };
  std::vector<Ref> refs;
  for (size_t k = 0; k < p.blocks.size(); ++k) {
    for (const BlockCoefficient& c : p.blocks[k].coefficients) refs.push_back({c.var, static_cast<int>(k), &c});
  }
  std::stable_sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) {
    return a.var != b.var ? a.var < b.var : a.block < b.block;
  });
  std::string line;
  for (const Ref& r : refs) {
    const SdpBlock& b = p.blocks[static_cast<size_t>(r.block)];
    std::string head;
    AppendInt(&head, r.var);
    head += ' ';
    AppendInt(&head, r.block + 1);
    head += ' ';
    auto emit = [&](int i, int j, double v) {
      if (v == 0.0) return;
      out += head;
      AppendInt(&out, i + 1);
      out += ' ';
      AppendInt(&out, j + 1);
      out += ' ';
      AppendNum(&out, v);
      out += '\n';
    };
    if (r.coef->IsDense()) {
      const Eigen::MatrixXd& d = r.coef->dense;
      if (d.cols() == 1 && b.size > 1) {
        for (int i = 0; i < b.size; ++i) emit(i, i, d(i, 0));
      } else {
        for (int i = 0; i < b.size; ++i) {
          for (int j = b.diagonal ? i : i; j < (b.diagonal ? i + 1 : b.size); ++j) emit(i, j, d(i, j));
        }
      }
    } else {
      std::vector<SymEntry> es = r.coef->entries;
      std::sort(es.begin(), es.end(), [](const SymEntry& a, const SymEntry& b2) {
        return a.row != b2.row ? a.row < b2.row : a.col < b2.col;
      });
      for (size_t q = 1; q < es.size(); ++q) {
        if (es[q].row == es[q - 1].row && es[q].col == es[q - 1].col) {
          throw InputError("cannot write SDPA file: block " + std::to_string(r.block + 1) + ", var " +
                           std::to_string(r.var) + " has a duplicate entry");
        }
      }
      for (const SymEntry& e : es) emit(e.row, e.col, e.value);
    }
  }
  return out;
}

void WriteSdpaFile(const SdpProblem& problem, const std::filesystem::path& path, const std::string& title) {
  WriteFileAtomically(path, FormatSdpa(problem, title));
}

void AccumulateCoefficient(const SdpBlock& block, const BlockCoefficient& coef, double scale, Eigen::MatrixXd* out) {
  Eigen::MatrixXd& o = *out;
  if (coef.IsDense()) {
    if (coef.dense.cols() == 1 && block.size > 1) {
      for (int i = 0; i < block.size; ++i) o(i, i) += scale * coef.dense(i, 0);
    } else {
      o.noalias() += scale * coef.dense;
    }
    return;
  }
  for (const SymEntry& e : coef.entries) {
    const double v = scale * e.value;
    o(e.row, e.col) += v;
    if (e.row != e.col) o(e.col, e.row) += v;
  }
}

}  // namespace fzlmi::lmi
