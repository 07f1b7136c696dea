// Compile-time probe (not built by default): one controller TU of the biped with the first
// SPWBC_MODES of its contact modes (1..4), SPWBC_FORMULATION RD|FD|DMC. Measured by
// benchmarks/compile/measure.sh (user CPU seconds of g++ -O3, the flags of the build).
#include "spwbc/robots/biped_wbc.hpp"

#ifndef SPWBC_MODES
#define SPWBC_MODES 4
#endif
#ifndef SPWBC_FORMULATION
#define SPWBC_FORMULATION RD
#endif

using namespace spwbc;
using M = wbc::BipedalModes;
template <int N>
struct FirstModes;
template <>
struct FirstModes<1> { using type = wbc::ModeList<M::At<0>>; };
template <>
struct FirstModes<2> { using type = wbc::ModeList<M::At<0>, M::At<1>>; };
template <>
struct FirstModes<3> { using type = wbc::ModeList<M::At<0>, M::At<1>, M::At<2>>; };
template <>
struct FirstModes<4> { using type = M; };
struct Probe : robots::BipedDescription {
  using Modes = FirstModes<SPWBC_MODES>::type;
};
using Ctrl = wbc::Wbc<Probe, wbc::Formulation::SPWBC_FORMULATION, robots::BipedStack>;

int main() {
  static const auto model = robots::makeBipedModel();
  static const auto loops = robots::makeBipedLoopModel(model);
  static wbc::RobotParameters<Probe> params;
  static Ctrl c(model, loops, params);
  static robots::BipedData data;
  const Vec<39> q = neutral(model);
  auto ref = wbc::holdReferences<Probe>(model, data, params, q);
  wbc::WbcOutput<Probe> out;
  return int(c.tick(q, Vec<34>::Zero(), ref, out));
}
