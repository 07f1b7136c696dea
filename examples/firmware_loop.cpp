// A firmware-style control loop: the pattern for running a spwbc controller on a robot's computer,
// here against a loopback backend (no physics: scripted readings of the reference biped swaying
// and squatting slowly, commands checked and discarded), so that what is measured is the loop:
// wake-up latency, compute time and deadline misses at the control rate.
//
//   start-up  mlockall(MCL_CURRENT | MCL_FUTURE) (no page faults later), optional SCHED_FIFO and
//             CPU pinning (--fifo PRIO, --cpu N; need the privileges), the controller, the robot,
//             every buffer allocated and touched once;
//   loop      sleep until the absolute deadline (clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME)
//             → read → state update (loop forward solvers, Sec. II-C) → controller tick
//             (RD-WBC by default) → command → write. A tick that ends after the next deadline
//             is a miss; periods already past are skipped (counted), not caught up in a burst.
//
// Run: ./firmware_loop [--controller rd|fd|dmc] [--ticks N] [--rate HZ] [--fifo PRIO] [--cpu N]
// Prints the statuses seen and the percentiles of wake-up latency and compute time (wall clock of
// the machine it runs on: a shared machine shows its neighbours in the tail).
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "percentile.hpp"
#include "reference_biped.hpp"  // the biped's controllers: extern templates
#include "spwbc/hardware/robot_interface.hpp"
#include "spwbc/hardware/state_update.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "spwbc/wbc/hold_references.hpp"

using namespace spwbc;
using robots::BipedDescription;
using BTree = robots::BipedTree;
constexpr int NA = BTree::NV_ACTUATED, NQ = BTree::NQ, NV = BTree::NV;

namespace {

/// Loopback backend: one period of a slow sway (readings with ground-truth base), replayed; the
/// commands are checked (finite, torques within the motor limits) and dropped.
class LoopbackRobot {
 public:
  static constexpr int kNumActuated = NA;
  LoopbackRobot(const robots::BipedModel& model, const robots::BipedLoopModel& loops, const Vec<NQ>& q0, int n, Scalar dt)
      : dt_(dt) {
    robots::BipedData data;
    robots::BipedLoopData ld;
    cycle_.resize(std::size_t(n));
    limit_ = hardware::actuatedLimits(model).effort;
    for (int k = 0; k < n; ++k) {
      const Scalar w = 2 * M_PI / (n * dt), t = k * dt, s = std::sin(w * t), c = std::cos(w * t);
      Vec<NQ> q = q0;
      Vec<NV> v = Vec<NV>::Zero();
      q[1] += 0.02 * s;
      v[4] = 0.02 * w * c;  // base linear velocity (body axes = world at identity orientation)
      q[2] -= 0.01 * s;
      v[5] = -0.01 * w * c;
      for (int i = 0; i < NA; ++i) {
        const Scalar si = std::sin(w * t + i), ci = std::cos(w * t + i);
        q[hardware::actuated_q<BTree>[std::size_t(i)]] += 0.03 * si;
        v[BTree::actuated_v[std::size_t(i)]] = 0.03 * w * ci;
      }
      solveForwardPosition(model, data, loops, ld, q);
      solveForwardVelocity(model, data, loops, ld, q, v);
      hardware::RobotReadingT<NA>& r = cycle_[std::size_t(k)];
      for (int i = 0; i < NA; ++i) {
        r.q_act[i] = q[hardware::actuated_q<BTree>[std::size_t(i)]];
        r.v_act[i] = v[BTree::actuated_v[std::size_t(i)]];
      }
      r.has_ground_truth = true;
      r.base_pose = q.head<7>();
      r.base_twist = v.head<6>();
      r.imu.quat = Quaternion(q[6], q[3], q[4], q[5]);
      r.imu.acc = Vector3(0, 0, 9.81);
    }
  }
  const hardware::RobotReadingT<NA>& read() {
    hardware::RobotReadingT<NA>& r = cycle_[std::size_t(k_ % long(cycle_.size()))];
    r.time = Scalar(k_) * dt_;
    return r;
  }
  void write(const hardware::JointCommandT<NA>& cmd) {
    if (!hardware::isValid(cmd) || (cmd.tau_ff.cwiseAbs() - limit_).maxCoeff() > 0) ++bad_commands_;
    ++k_;
  }
  Scalar period() const { return dt_; }
  long badCommands() const { return bad_commands_; }

 private:
  std::vector<hardware::RobotReadingT<NA>> cycle_;
  Vec<NA> limit_;
  Scalar dt_;
  long k_ = 0, bad_commands_ = 0;
};
static_assert(hardware::RobotInterface<LoopbackRobot>);

struct Options {
  std::string controller = "rd";
  long ticks = 10000;
  double rate = 1000;
  int fifo = 0;  // SCHED_FIFO priority, 0 = not requested
  int cpu = -1;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* val = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--controller" && val) o.controller = argv[++i];
    else if (a == "--ticks" && val) o.ticks = std::atol(argv[++i]);
    else if (a == "--rate" && val) o.rate = std::atof(argv[++i]);
    else if (a == "--fifo" && val) o.fifo = std::atoi(argv[++i]);
    else if (a == "--cpu" && val) o.cpu = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: firmware_loop [--controller rd|fd|dmc] [--ticks N] [--rate HZ] [--fifo PRIO] [--cpu N]\n");
      return false;
    }
  }
  return (o.controller == "rd" || o.controller == "fd" || o.controller == "dmc") && o.ticks > 0 && o.rate > 0;
}

long ns(const timespec& t) { return long(t.tv_sec) * 1000000000L + t.tv_nsec; }
timespec ts(long n) { return timespec{time_t(n / 1000000000L), long(n % 1000000000L)}; }

void printPercentiles(const char* what, const std::vector<float>& x) {
  using examples::percentile;
  std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.1f |\n", what, percentile(x, 0.5), percentile(x, 0.99),
              percentile(x, 0.999), percentile(x, 0.99999), percentile(x, 1.0));
}

template <class Ctrl>
int run(const Options& opt, const char* name) {
  // --- Start-up: everything that allocates or may fault happens here ---------------------------
  const robots::BipedModel model = robots::makeBipedModel();
  const robots::BipedLoopModel loops = robots::makeBipedLoopModel(model);
  const auto params = robots::bipedParameters();
  robots::BipedData data;
  robots::BipedLoopData ld;
  Vec<NQ> q0;
  if (!robots::bipedCrouchedConfiguration(model, loops, q0)) {
    std::fprintf(stderr, "stance failed\n");
    return 1;
  }
  const Scalar dt = 1.0 / opt.rate;
  LoopbackRobot robot(model, loops, q0, int(std::lround(2.0 / dt)), dt);  // a 2 s sway cycle
  static Ctrl ctrl(model, loops, params);  // static: a controller is large (hundreds of kB)
  wbc::References<BipedDescription> ref = wbc::holdReferences<BipedDescription>(model, data, params, q0);
  typename Ctrl::Output out;
  hardware::JointCommandT<NA> cmd;
  Vec<NQ> q = q0;
  Vec<NV> v = Vec<NV>::Zero();
  std::vector<float> wake_us(std::size_t(opt.ticks)), compute_us(std::size_t(opt.ticks));  // touched: no faults later
  std::array<long, 16> statuses{};
  long misses = 0, skipped = 0, state_failures = 0;

  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  bool fifo = false, pinned = false;
  if (opt.fifo > 0) {
    sched_param sp{};
    sp.sched_priority = opt.fifo;
    fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  }
  if (opt.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(opt.cpu, &set);
    pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  }
  std::printf("firmware_loop: biped %s, %ld ticks at %.0f Hz; mlockall %s, SCHED_FIFO %s, CPU pinning %s\n", name,
              opt.ticks, opt.rate, locked ? "yes" : "no (not permitted)",
              opt.fifo > 0 ? (fifo ? "yes" : "no (not permitted)") : "not requested",
              opt.cpu >= 0 ? (pinned ? "yes" : "no (not permitted)") : "not requested");

  // --- The loop: no allocation, no system call but the clock and the sleep ----------------------
  const long period = std::lround(1e9 / opt.rate);
  timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  long deadline = ns(now) + 10 * period;
  for (long k = 0; k < opt.ticks; ++k) {
    const timespec d = ts(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &d, nullptr) != 0) {
    }
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long woke = ns(now);

    const hardware::RobotReadingT<NA>& r = robot.read();
    if (!hardware::updateState<robots::BipedLoops>(model, data, loops, ld, r, q, v).ok()) ++state_failures;
    const Scalar t = Scalar(k) * dt;
    ref.frame[robots::BipedFrames::pelvis].p = q0.head<3>() + Vector3(0, 0.01 * std::sin(M_PI * t), 0);
    const wbc::WbcStatus st = ctrl.tick(q, v, ref, out);
    ++statuses[std::size_t(st)];
    cmd.tau_ff = out.tau;  // torque mode: the WBC's torques, no drive PD
    robot.write(cmd);

    clock_gettime(CLOCK_MONOTONIC, &now);
    const long done = ns(now);
    wake_us[std::size_t(k)] = float(double(woke - deadline) * 1e-3);
    compute_us[std::size_t(k)] = float(double(done - woke) * 1e-3);
    deadline += period;
    if (done > deadline) {
      ++misses;
      while (deadline < done) {  // skip the periods already past
        deadline += period;
        ++skipped;
      }
    }
  }

  std::printf("statuses:");
  for (std::size_t s = 0; s < statuses.size(); ++s)
    if (statuses[s]) std::printf(" %s %ld", wbc::to_string(wbc::WbcStatus(s)), statuses[s]);
  std::printf("; state-update failures %ld; invalid commands %ld\n", state_failures, robot.badCommands());
  std::printf("deadline misses %ld of %ld ticks (%.4f %%), periods skipped %ld\n", misses, opt.ticks,
              100.0 * double(misses) / double(opt.ticks), skipped);
  std::printf("| µs | median | p99 | p99.9 | p99.999 | max |\n|---|---|---|---|---|---|\n");
  printPercentiles("wake-up latency", wake_us);
  printPercentiles("compute (read → write)", compute_us);
  return statuses[std::size_t(wbc::WbcStatus::Ok)] == opt.ticks && robot.badCommands() == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  if (opt.controller == "fd") return run<robots::BipedFdWbc>(opt, "FD-WBC");
  if (opt.controller == "dmc") return run<robots::BipedDmc>(opt, "DMC");
  return run<robots::BipedRdWbc>(opt, "RD-WBC");
}
