// expect: FrameTask<FrameId>: the frame id is not a frame of the description
#include "spwbc/robots/biped_wbc.hpp"
using namespace spwbc;
using BadStack = wbc::TableIStack<7>;  // the biped has frames 0..2
int main() {
  static const auto model = robots::makeBipedModel();
  static const auto loops = robots::makeBipedLoopModel(model);
  static wbc::Wbc<robots::BipedDescription, wbc::Formulation::RD, BadStack> rd(model, loops, robots::bipedParameters());
  return rd.ok() ? 0 : 1;
}
