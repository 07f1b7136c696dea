// spwbc_hqp_replay <file> [--tol T] [--eps E] [--every N]: re-solves recorded HQPs
// (tools/hqp_replay.hpp; one problem, or a sequence such as bench_rd_vs_fd --dump_hqp writes)
// offline with the independent reference implementation of eq. 11 (tools/reference_hqp.hpp:
// explicit slacks, SVD null spaces, primal active set) and compares it with the recorded
// solutions: ||xi_ref - xi|| / max(1, ||xi_ref||) and each level's task residual ||A_i xi - b_i||
// (relative to max(1, the reference's)). --every N re-solves every N-th problem of a sequence.
// Exit code 0 when every re-solved problem agrees to --tol (default 1e-6, relative) and the
// recorded bounds hold (1e-9).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hqp_replay.hpp"
#include "reference_hqp.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <replay file> [--tol T] [--eps E] [--every N]\n", argv[0]);
    return 2;
  }
  double tol = 1e-6, eps = 1e-8;
  int every = 1;
  for (int i = 2; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--tol")) tol = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--eps")) eps = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--every")) every = std::max(1, std::atoi(argv[++i]));
  }
  std::vector<spwbc::tools::ReplayProblem> seq;
  if (!spwbc::tools::readReplaySequence(argv[1], seq) || seq.empty()) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 2;
  }
  const bool single = seq.size() == 1;
  double worst_xi = 0, worst_task = 0, worst_bound = 0;
  int solved = 0, failed = 0, over = 0;
  for (std::size_t k = 0; k < seq.size(); k += std::size_t(every)) {
    const auto& p = seq[k];
    std::vector<spwbc::test::RefLevel> levels;
    for (const auto& L : p.levels) levels.push_back({L.A, L.b, L.D, L.lo, L.hi});
    const auto ref = spwbc::test::referenceHqp(levels, p.lb, p.ub, eps);
    const double bound = std::max(0.0, std::max((p.lb - p.solution).maxCoeff(), (p.solution - p.ub).maxCoeff()));
    worst_bound = std::max(worst_bound, bound);
    if (single) std::printf("problem: %d variables, %zu levels\n", p.nv, p.levels.size());
    double task = 0;
    for (std::size_t i = 0; i < p.levels.size(); ++i) {
      const auto& L = p.levels[i];
      const double rr = (L.A * p.solution - L.b).norm();
      const double rf = ref.ok ? (L.A * ref.xi - L.b).norm() : NAN;
      if (ref.ok) task = std::max(task, std::fabs(rr - rf) / std::max(1.0, rf));
      if (single)
        std::printf("  level %zu: %ld eq, %ld ineq; ||A xi - b|| recorded %.3e, reference %.3e\n", i, long(L.A.rows()),
                    long(L.D.rows()), rr, rf);
    }
    if (!ref.ok) {
      ++failed;
      continue;
    }
    ++solved;
    const double diff = (ref.xi - p.solution).norm() / std::max(1.0, ref.xi.norm());
    worst_xi = std::max(worst_xi, diff);
    worst_task = std::max(worst_task, task);
    over += diff > tol || bound > 1e-9;
  }
  std::printf("%zu problems in %s, %d re-solved (every %d-th), reference did not converge on %d\n", seq.size(), argv[1],
              solved + failed, every, failed);
  std::printf("bound violation of the recorded solutions: %.3e\n", worst_bound);
  std::printf("||xi_reference - xi_recorded|| / max(1, ||xi_reference||): worst %.3e (tol %.1e, %d over)\n", worst_xi,
              tol, over);
  std::printf("level task residuals, |recorded - reference| / max(1, reference): worst %.3e\n", worst_task);
  return (failed == 0 && over == 0) ? 0 : 1;
}
