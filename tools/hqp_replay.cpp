// spwbc_hqp_replay <file>: re-solves a recorded HQP (tools/hqp_replay.hpp) offline with the
// independent reference implementation of eq. 11 (tools/reference_hqp.hpp: explicit slacks,
// SVD null spaces, primal active set) and compares it with the recorded solution.
// Exit code 0 when both agree to --tol (default 1e-6, relative) and the bounds hold.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hqp_replay.hpp"
#include "reference_hqp.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <replay file> [--tol T] [--eps E]\n", argv[0]);
    return 2;
  }
  double tol = 1e-6, eps = 1e-8;
  for (int i = 2; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--tol")) tol = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--eps")) eps = std::atof(argv[++i]);
  }
  spwbc::tools::ReplayProblem p;
  if (!spwbc::tools::readReplay(argv[1], p)) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 2;
  }
  std::vector<spwbc::test::RefLevel> levels;
  for (const auto& L : p.levels) levels.push_back({L.A, L.b, L.D, L.lo, L.hi});
  const auto ref = spwbc::test::referenceHqp(levels, p.lb, p.ub, eps);
  const double bound_rec = std::max((p.lb - p.solution).maxCoeff(), (p.solution - p.ub).maxCoeff());
  std::printf("problem: %d variables, %zu levels\n", p.nv, p.levels.size());
  for (std::size_t i = 0; i < p.levels.size(); ++i) {
    const auto& L = p.levels[i];
    const double rr = (L.A * p.solution - L.b).norm();
    const double rf = ref.ok ? (L.A * ref.xi - L.b).norm() : NAN;
    std::printf("  level %zu: %ld eq, %ld ineq; ||A xi - b|| recorded %.3e, reference %.3e\n", i, long(L.A.rows()),
                long(L.D.rows()), rr, rf);
  }
  std::printf("bound violation of the recorded solution: %.3e\n", std::max(0.0, bound_rec));
  if (!ref.ok) {
    std::printf("reference solver did not converge\n");
    return 1;
  }
  const double diff = (ref.xi - p.solution).norm() / std::max(1.0, ref.xi.norm());
  std::printf("||xi_reference - xi_recorded|| / max(1, ||xi_reference||) = %.3e (tol %.1e)\n", diff, tol);
  return (diff <= tol && bound_rec <= 1e-9) ? 0 : 1;
}
