// Prints the reference biped: its spanning tree, joint categories, sizes, masses and limits.
#include <cstdio>

#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

int main() {
  using namespace spwbc;
  using T = robots::BipedTree;
  static const auto model = robots::makeBipedModel();
  static robots::BipedData data;
  const auto q = robots::bipedStandingConfiguration();
  std::printf("spwbc reference biped: %d bodies, nq = %d, nv = %d (6 base + %d joints)\n", T::NB, T::NQ, T::NV,
              T::NV_JOINTS);
  std::printf("  actuated DoFs %d, passive %d; serial %d, parallel-mechanism %d\n", T::NV_ACTUATED, T::NV_PASSIVE,
              T::NV_SERIAL, T::NV_PARALLEL);
  std::printf("  %-14s %-10s %-14s %-10s %-9s %6s %8s %8s %8s\n", "body", "joint", "parent", "actuation", "mechanism",
              "mass", "lower", "upper", "effort");
  for (int i = 0; i < T::NB; ++i) {
    const auto b = std::size_t(i);
    const int iq = T::idx_q[b], iv = T::idx_v[b];
    const bool rev = T::kinds[b] == JointKind::Revolute;
    std::printf("  %-14s %-10s %-14s %-10s %-9s %6.2f ", model.names[b], to_string(T::kinds[b]),
                T::parents[b] < 0 ? "world" : model.names[std::size_t(T::parents[b])], to_string(T::actuations[b]),
                to_string(T::mechanisms[b]), model.inertia[b].m);
    if (rev)
      std::printf("%8.3f %8.3f %8.1f\n", model.lowerPositionLimit[iq], model.upperPositionLimit[iq], model.effortLimit[iv]);
    else
      std::printf("%8s %8s %8s\n", "-", "-", "-");
  }
  const Vector3 com = centerOfMass(model, data, q);
  const auto& g = computeGeneralizedGravity(model, data, q);
  std::printf("  total mass %.2f kg, standing pelvis height %.3f m, CoM (%.3f, %.3f, %.3f) m\n", model.totalMass(),
              q[2], com.x(), com.y(), com.z());
  std::printf("  gravity wrench on the base while standing: |f| = %.1f N (m g = %.1f N)\n", g.segment<3>(3).norm(),
              model.totalMass() * 9.81);
  std::printf("  loop closures (closed by the loops layer): 4 spherical rod-foot joints, 12 rows\n");
  return 0;
}
