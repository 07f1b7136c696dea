#pragma once
/// @file state_record.hpp
/// A recording of a controller's inputs, one record per tick: the state (q, v) and the References
/// the tick read, so that a simulated run can be replayed tick by tick outside the simulator
/// (biped_sim --record FILE writes one; bench_rd_vs_fd --replay=FILE times and checks it).
///
/// File: a RecordHeader, then per tick the doubles of recordFields() in host byte order (mode,
/// q (NQ), v (NV), per frame R (row-major 9), p (3), twist (6), accel (6), per contact wrench (6),
/// posture q (NQ) and v (NV), CoM p (3), twist (6), accel (6)) and one more: the contact-wrench
/// task's weight of the tick (ContactWrenchTracking::weight; < 0: the task's default), which a
/// replay sets so that it solves the problems the run solved (files of version 1, without it, read
/// as the task's default).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "spwbc/wbc/references.hpp"
#include "spwbc/wbc/tasks.hpp"

namespace spwbc::examples {

struct RecordHeader {
  char magic[8] = {'S', 'P', 'W', 'B', 'R', 'E', 'C', '2'};
  char robot[16] = {};
  std::int32_t nq = 0, nv = 0, nf = 0, nct = 0;
};

/// Calls f(pointer, count) on every field of one record, in file order (the writer and the reader
/// share this walk, so they cannot disagree). The writer passes const objects (f gets const
/// double*), the reader mutable ones.
template <class Mode, class Q, class V, class Refs, class F>
void recordFields(Mode& mode, Q& q, V& v, Refs& r, F&& f) {
  f(&mode, 1);
  f(q.data(), int(q.size()));
  f(v.data(), int(v.size()));
  auto frame = [&](auto& x) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) f(&x.R(i, j), 1);
    f(x.p.data(), 3);
    f(x.twist.data(), 6);
    f(x.accel.data(), 6);
  };
  for (auto& x : r.frame) frame(x);
  for (auto& w : r.wrench) f(w.data(), 6);
  f(r.q.data(), int(r.q.size()));
  f(r.v.data(), int(r.v.size()));
  frame(r.com);
}

/// Writes records through a stdio buffer allocated at open() (no allocation per record).
template <class D>
class StateRecorder {
 public:
  ~StateRecorder() { close(); }
  bool open(const std::string& path, const char* robot) {
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_) return false;
    buffer_.resize(std::size_t(1) << 20);
    std::setvbuf(f_, buffer_.data(), _IOFBF, buffer_.size());
    RecordHeader h;
    std::strncpy(h.robot, robot, sizeof h.robot - 1);
    h.nq = D::Tree::NQ;
    h.nv = D::Tree::NV;
    h.nf = D::Frames::N;
    h.nct = D::Contacts::N;
    return std::fwrite(&h, sizeof h, 1, f_) == 1;
  }
  void write(const Vec<D::Tree::NQ>& q, const Vec<D::Tree::NV>& v, const wbc::References<D>& r,
             double wrench_weight = -1.0) {
    if (!f_) return;
    const double mode = r.mode;
    recordFields(mode, q, v, r, [&](const double* p, int n) {
      ok_ = ok_ && std::fwrite(p, sizeof(double), std::size_t(n), f_) == std::size_t(n);
    });
    ok_ = ok_ && std::fwrite(&wrench_weight, sizeof(double), 1, f_) == 1;
    ++count_;
  }
  /// Flushes and closes; false if any write failed.
  bool close() {
    if (f_) {
      ok_ = std::fclose(f_) == 0 && ok_;
      f_ = nullptr;
    }
    return ok_;
  }
  long count() const { return count_; }

 private:
  std::FILE* f_ = nullptr;
  std::vector<char> buffer_;
  bool ok_ = true;
  long count_ = 0;
};

/// One recorded tick.
template <class D>
struct RecordedTick {
  Vec<D::Tree::NQ> q;
  Vec<D::Tree::NV> v;
  wbc::References<D> ref;
  double wrench_weight = -1.0;  ///< ContactWrenchTracking::weight of the tick (< 0: the task's default)
};

/// Reads a recording of robot `robot`; false with a message in `error` on a missing file, another
/// robot, an unknown format version or sizes that differ from D's.
template <class D>
bool readRecord(const std::string& path, const char* robot, std::vector<RecordedTick<D>>& out, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  RecordHeader h, expect;
  const bool read_ok = std::fread(&h, sizeof h, 1, f) == 1;
  // version 1 (magic ...1) has no per-tick weight: its ticks ran at the task's default
  const bool v1 = read_ok && std::memcmp(h.magic, expect.magic, 7) == 0 && h.magic[7] == '1';
  const bool header_ok = read_ok && (v1 || std::memcmp(h.magic, expect.magic, 8) == 0);
  if (!header_ok || std::strncmp(h.robot, robot, sizeof h.robot) != 0 || h.nq != D::Tree::NQ || h.nv != D::Tree::NV ||
      h.nf != D::Frames::N || h.nct != D::Contacts::N) {
    const bool other_version = read_ok && !header_ok && std::memcmp(h.magic, expect.magic, 7) == 0;
    error = path + (other_version ? std::string(": a recording format this reader does not know")
                                  : ": not a recording of " + std::string(robot));
    std::fclose(f);
    return false;
  }
  bool ok = true;
  while (ok) {
    RecordedTick<D> t;
    double mode = 0;
    recordFields(mode, t.q, t.v, t.ref, [&](double* p, int n) {
      ok = ok && std::fread(p, sizeof(double), std::size_t(n), f) == std::size_t(n);
    });
    if (!v1) ok = ok && std::fread(&t.wrench_weight, sizeof(double), 1, f) == 1;
    if (!ok) break;
    t.ref.mode = int(mode);
    out.push_back(t);
  }
  std::fclose(f);
  return true;
}

/// The contact-wrench task's weight of controller c per recorded tick (RecordedTick::wrench_weight,
/// < 0: the task's default), so that a replay solves the problems the run solved; the default is
/// back when the guard goes.
template <class C>
class RecordedWrenchWeight {
 public:
  explicit RecordedWrenchWeight(C& c) : c_(c) {
    std::apply([&](auto&... t) { (read(t), ...); }, c_.tasks());
  }
  ~RecordedWrenchWeight() { set(-1.0); }
  void set(double w) {
    const double x = w >= 0 ? w : default_;
    if (x == current_) return;
    current_ = x;
    std::apply([&](auto&... t) { (write(t, x), ...); }, c_.tasks());
  }

 private:
  template <class T>
  void read(const T& t) {
    if constexpr (std::is_same_v<T, wbc::ContactWrenchTracking>) default_ = current_ = t.weight;
  }
  template <class T>
  static void write(T& t, double w) {
    if constexpr (std::is_same_v<T, wbc::ContactWrenchTracking>) t.weight = w;
  }
  C& c_;
  double default_ = -1.0, current_ = -1.0;
};

}  // namespace spwbc::examples
