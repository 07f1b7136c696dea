// model_error <record> [--from TICK] [--ticks N]: Table III on a recorded MuJoCo run of the
// reference biped (biped_sim --record FILE): the actuated torques of eq. 10 with the full
// dynamics of the parallel mechanisms against the simplified ones (their inertial term H_pm v̇
// dropped, Sec. III-A), as NTPE and CPE (wbc/torque_conversion.hpp) over the chosen ticks.
//
// Every recorded tick is replayed through FD-WBC (in order, warm-started as in the run); its
// solution gives the motion v̇* (loop-consistent: FD keeps eq. 6) and the contact wrenches F*.
// The serial demands are those of the robot without its mechanisms, τ^d = H v̇* + C + g − J_cᵀ F*
// − (H_pm v̇* + C_pm + g_pm) at the non-parallel joints (zero at the parallel ones), and eq. 10
// distributes u = τ^d + H_pm v̇* + C_pm + g_pm (full) or u = τ^d + C_pm + g_pm (simplified) to the
// motors. Rates are the recorded motor velocities. Reported per contact phase and overall.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <spwbc/robots/biped_wbc.hpp>
#include <spwbc/wbc/torque_conversion.hpp>

#include "reference_biped.hpp"
#include "state_record.hpp"

using namespace spwbc;
using namespace spwbc::robots;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <record of biped_sim --record> [--from TICK] [--ticks N]\n", argv[0]);
    return 2;
  }
  long from = 0, count = -1;
  for (int i = 2; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--from")) from = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--ticks")) count = std::atol(argv[++i]);
  }
  std::vector<examples::RecordedTick<BipedDescription>> rec;
  std::string error;
  if (!examples::readRecord<BipedDescription>(argv[1], "biped", rec, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  static const BipedModel model = makeBipedModel();
  static const BipedLoopModel loops = makeBipedLoopModel(model);
  static const auto params = bipedParameters();
  static const BipedModel pm = wbc::mechanismModel(model);
  static BipedFdWbc fd(model, loops, params);
  static BipedData d, dm;
  static BipedLoopData ld;
  static wbc::TorqueConversion<BipedTree, BipedLoops::NC> conv;
  constexpr int NA = BipedTree::NV_ACTUATED, NV = BipedTree::NV;
  const Vec<NA> lim = Vec<NA>::Constant(1e4);  // the unconstrained eq. 10: the model error, not the limits
  wbc::ModelErrorMetrics<NA> all, phase[4];
  long used = 0, not_ok = 0;
  const long end = count < 0 ? long(rec.size()) : std::min<long>(long(rec.size()), from + count);
  examples::RecordedWrenchWeight<BipedFdWbc> weight(fd);  // each tick's problem as the run solved it
  for (long k = 0; k < end; ++k) {
    const auto& t = rec[std::size_t(k)];
    weight.set(t.wrench_weight);
    WbcOutput out;
    const auto st = fd.tick(t.q, t.v, t.ref, out);
    if (k < from) continue;
    if (st != wbc::WbcStatus::Ok) {
      ++not_ok;
      continue;
    }
    Vec<NV> e = rnea(model, d, t.q, t.v, out.vdot);
    computeJointJacobians(model, d, t.q);
    for (int c = 0; c < BipedDescription::Contacts::N; ++c) {
      const int f = BipedDescription::Contacts::frame[std::size_t(c)];
      Mat<6, NV> Jc;
      getFrameJacobian(model, d, BipedDescription::Frames::body[std::size_t(f)], params.frame_placement[std::size_t(f)],
                       ReferenceFrame::LocalWorldAligned, Jc);
      e -= Jc.transpose() * out.wrench[std::size_t(c)];
    }
    const Vec<NV> mech = rnea(pm, dm, t.q, t.v, out.vdot);
    const Vec<NV> mech_simplified = nonLinearEffects(pm, dm, t.q, t.v);
    Vec<NV> taud = e - mech;
    for (int kk : BipedTree::parallel_v) taud[kk] = 0;
    computeLoopJacobian(model, d, loops, ld);
    Vec<NA> tf, ts, rates;
    if (conv.solve(Vec<NV>(taud + mech), ld.J, -lim, lim) != qp::QpStatus::Optimal) continue;
    tf = conv.tau;
    if (conv.solve(Vec<NV>(taud + mech_simplified), ld.J, -lim, lim) != qp::QpStatus::Optimal) continue;
    ts = conv.tau;
    for (int i = 0; i < NA; ++i) rates[i] = t.v[BipedTree::actuated_v[std::size_t(i)]];
    all.add(tf, ts, rates);
    if (t.ref.mode >= 0 && t.ref.mode < 4) phase[t.ref.mode].add(tf, ts, rates);
    ++used;
  }
  std::printf("model_error: %ld ticks from tick %ld of %s (%ld not Ok under FD-WBC, skipped)\n", used, from, argv[1], not_ok);
  const char* names[4] = {"DS", "LS", "RS", "NS"};
  for (int p = 0; p < 4; ++p)
    if (phase[p].samples > 0)
      std::printf("  %s  %5d ticks  NTPE %6.3f %%  CPE %6.3f %%\n", names[p], phase[p].samples, phase[p].ntpe(), phase[p].cpe());
  std::printf("  all %5d ticks  NTPE %6.3f %%  CPE %6.3f %%\n", all.samples, all.ntpe(), all.cpe());
  return used > 0 ? 0 : 1;
}
