#include "fzlmi/design/margin_solvers.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "fzlmi/core/word_list.hpp"

namespace fzlmi::design {

namespace {
constexpr const char* kCsdp = "/usr/bin/csdp";

std::string Tail(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}
}  // namespace

bool CsdpAvailable() { return ::access(kCsdp, X_OK) == 0; }

MarginSolver CsdpMarginSolver() {
  return [](const lmi::SdpProblem& p) {
    static std::atomic<long> counter{0};
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() /
                         ("fzlmi_csdp_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir);
    const fs::path in = dir / "margin.dat-s", out = dir / "margin.sol", log = dir / "csdp.log";
    MarginSolution s;
    s.solver = "csdp (coinor-csdp, SDPA file)";
    try {
      lmi::WriteSdpaFile(p, in, "fzlmi margin problem");
      const std::string cmd = std::string(kCsdp) + " '" + in.string() + "' '" + out.string() + "' > '" + log.string() +
                              "' 2>&1";
      const int rc = std::system(cmd.c_str());
      const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
      std::ifstream f(out);
      Eigen::VectorXd x(p.num_vars);
      bool ok = static_cast<bool>(f);
      for (int i = 0; ok && i < p.num_vars; ++i) ok = static_cast<bool>(f >> x(i));
      s.message = "csdp exit " + std::to_string(code) + ": " + Tail(log);
      if (ok && (code == 0 || code == 3) && x.allFinite()) {
        s.status = MarginSolution::Status::kSolved;
        s.x = x;
        s.t = x(p.num_vars - 1);
      }
    } catch (...) {
      fs::remove_all(dir);
      throw;
    }
    fs::remove_all(dir);
    return s;
  };
}

MarginSolver BarrierMarginSolver(const lmi::BarrierSolverOptions& options) {
  return [options](const lmi::SdpProblem& p) {
    const lmi::BarrierSolver solver(options);
    const lmi::BarrierSolverResult r = solver.Solve(p, lmi::SolveMode::kMaximiseMargin);
    MarginSolution s;
    s.solver = "fzlmi barrier solver (LMI core)";
    s.message = r.summary.BriefReport();
    const auto st = r.summary.status;
    // Optimal, or "marginal" (t* within tolerance of 0): both are answers for t*.
    if ((st == lmi::SolverStatus::kOptimal || st == lmi::SolverStatus::kMarginal) && r.x.size() == p.num_vars &&
        r.x.allFinite()) {
      s.status = MarginSolution::Status::kSolved;
      s.x = r.x;
      s.t = r.x(p.num_vars - 1);
    }
    return s;
  };
}

std::vector<std::string> AvailableMarginSolvers() {
  std::vector<std::string> v = {"barrier"};
  if (CsdpAvailable()) v.push_back("csdp");
  return v;
}

const char* ToString(MarginSolverKind k) { return k == MarginSolverKind::kCsdp ? "csdp" : "barrier"; }

MarginSolverKind ParseMarginSolverKind(const std::string& text, const std::string& what) {
  if (text == "barrier") return MarginSolverKind::kBarrier;
  if (text == "csdp") return MarginSolverKind::kCsdp;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"barrier", "csdp"}, text));
}

MarginSolver MakeMarginSolver(MarginSolverKind kind, const lmi::BarrierSolverOptions& barrier) {
  if (kind == MarginSolverKind::kBarrier) return BarrierMarginSolver(barrier);
  if (!CsdpAvailable()) throw InputError("solver 'csdp': /usr/bin/csdp is not installed (apt-get install coinor-csdp)");
  return CsdpMarginSolver();
}

}  // namespace fzlmi::design
