// A minimal firmware-style consumer of an installed spwbc.
#include <cstdio>
#include <spwbc/algorithms.hpp>
#include <spwbc/robots/biped.hpp>

int main() {
  static const auto model = spwbc::robots::makeBipedModel();
  static spwbc::robots::BipedData data;
  const auto q = spwbc::robots::bipedStandingConfiguration();
  const auto& g = spwbc::computeGeneralizedGravity(model, data, q);
  // Standing still, the base carries the weight: the vertical base force equals m g.
  const double fz = g.segment<3>(3).norm();
  std::printf("consumer: nv = %d, mass = %.2f kg, |g_base,lin| = %.3f N\n", spwbc::robots::BipedTree::NV,
              model.totalMass(), fz);
  return (fz > 588.0 && fz < 589.2) ? 0 : 1;
}
