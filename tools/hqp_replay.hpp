#pragma once
// Replay of one HQP (eq. 11) problem: write every level's A, b, D, lo, hi, the variable bounds and
// the solution of one controller tick to a plain-text file, read it back into dynamic-size
// matrices, and re-solve it offline (tools/hqp_replay.cpp) or with any other QP solver.
// Offline code (it does I/O and allocates): not under include/, never in the control loop.
//
// Format (whitespace separated, '#' starts a comment line):
//   spwbc-hqp 1
//   variables <nv> levels <L>
//   level <i> eq <ne> ineq <ni>
//   A <ne*nv numbers, row-major>  b <ne>  D <ni*nv, row-major>  lo <ni>  hi <ni>
//   ... (every level)
//   lb <nv>  ub <nv>
//   solution <nv>
// Infinite bounds are written as inf / -inf.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace spwbc::tools {

struct ReplayLevel {
  Eigen::MatrixXd A, D;
  Eigen::VectorXd b, lo, hi;
};
struct ReplayProblem {
  int nv = 0;
  std::vector<ReplayLevel> levels;
  Eigen::VectorXd lb, ub, solution;
};

namespace detail {
inline void put(std::FILE* f, double x) {
  if (std::isinf(x)) std::fputs(x > 0 ? " inf" : " -inf", f);
  else std::fprintf(f, " %.17g", x);
}
template <class M>
void putMatrix(std::FILE* f, const char* name, const M& m) {
  std::fprintf(f, "%s", name);
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) put(f, m(r, c));
  std::fputc('\n', f);
}
template <class Hqp, std::size_t... I>
void putLevels(std::FILE* f, const Hqp& h, std::index_sequence<I...>) {
  (([&] {
     const auto& L = h.template level<int(I)>();
     std::fprintf(f, "level %d eq %d ineq %d\n", int(I), int(L.A.rows()), int(L.D.rows()));
     putMatrix(f, "A", L.A);
     putMatrix(f, "b", L.b.transpose());
     putMatrix(f, "D", L.D);
     putMatrix(f, "lo", L.lo.transpose());
     putMatrix(f, "hi", L.hi.transpose());
   }()),
   ...);
}
inline double readNumber(std::istream& in) {
  std::string t;
  in >> t;
  if (t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  return std::stod(t);
}
inline bool expect(std::istream& in, const char* word) {
  std::string t;
  in >> t;
  return t == word;
}
inline void readMatrix(std::istream& in, Eigen::MatrixXd& m, int rows, int cols) {
  m.resize(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = readNumber(in);
}
inline void readVector(std::istream& in, Eigen::VectorXd& v, int n) {
  v.resize(n);
  for (int i = 0; i < n; ++i) v(i) = readNumber(in);
}
}  // namespace detail

/// Appends the problem data currently held by an spwbc::qp::Hqp (after a solve) to an open file;
/// a file may hold a sequence of problems (consecutive ticks), read back by readReplaySequence.
template <class Hqp>
bool writeReplay(std::FILE* f, const Hqp& h) {
  std::fprintf(f, "spwbc-hqp 1\nvariables %d levels %d\n", Hqp::kNumVariables, Hqp::kNumLevels);
  detail::putLevels(f, h, std::make_index_sequence<std::size_t(Hqp::kNumLevels)>{});
  detail::putMatrix(f, "lb", h.lb.transpose());
  detail::putMatrix(f, "ub", h.ub.transpose());
  detail::putMatrix(f, "solution", h.solution().transpose());
  return std::ferror(f) == 0;
}

/// Writes the problem data currently held by an spwbc::qp::Hqp (after a solve) to `path`.
template <class Hqp>
bool writeReplay(const char* path, const Hqp& h) {
  std::FILE* f = std::fopen(path, "w");
  if (!f) return false;
  const bool ok = writeReplay(f, h);
  return std::fclose(f) == 0 && ok;
}

namespace detail {
inline bool readProblem(std::istream& in, ReplayProblem& p) {
  int version = 0, nl = 0;
  if (!detail::expect(in, "spwbc-hqp") || !(in >> version) || version != 1) return false;
  if (!detail::expect(in, "variables") || !(in >> p.nv) || !detail::expect(in, "levels") || !(in >> nl)) return false;
  p.levels.resize(std::size_t(nl));
  for (int i = 0; i < nl; ++i) {
    int idx = 0, ne = 0, ni = 0;
    if (!detail::expect(in, "level") || !(in >> idx) || idx != i || !detail::expect(in, "eq") || !(in >> ne) ||
        !detail::expect(in, "ineq") || !(in >> ni))
      return false;
    auto& L = p.levels[std::size_t(i)];
    if (!detail::expect(in, "A")) return false;
    detail::readMatrix(in, L.A, ne, p.nv);
    if (!detail::expect(in, "b")) return false;
    detail::readVector(in, L.b, ne);
    if (!detail::expect(in, "D")) return false;
    detail::readMatrix(in, L.D, ni, p.nv);
    if (!detail::expect(in, "lo")) return false;
    detail::readVector(in, L.lo, ni);
    if (!detail::expect(in, "hi")) return false;
    detail::readVector(in, L.hi, ni);
  }
  if (!detail::expect(in, "lb")) return false;
  detail::readVector(in, p.lb, p.nv);
  if (!detail::expect(in, "ub")) return false;
  detail::readVector(in, p.ub, p.nv);
  if (!detail::expect(in, "solution")) return false;
  detail::readVector(in, p.solution, p.nv);
  return bool(in) || in.eof();
}

inline bool uncommented(const char* path, std::stringstream& in) {
  std::ifstream file(path);
  if (!file) return false;
  for (std::string line; std::getline(file, line);)
    if (line.empty() || line[0] != '#') in << line << '\n';
  return true;
}
}  // namespace detail

/// Reads a replay file (its first problem); false on a malformed file.
inline bool readReplay(const char* path, ReplayProblem& p) {
  std::stringstream in;
  return detail::uncommented(path, in) && detail::readProblem(in, p);
}

/// Reads every problem of a replay file written problem after problem; false on a malformed one.
inline bool readReplaySequence(const char* path, std::vector<ReplayProblem>& seq) {
  std::stringstream in;
  if (!detail::uncommented(path, in)) return false;
  seq.clear();
  while (in >> std::ws, !in.eof()) {
    seq.emplace_back();
    if (!detail::readProblem(in, seq.back())) return false;
  }
  return true;
}

}  // namespace spwbc::tools
