// expect: a Frame<Body> of the description names a body that is not in the tree
#include "spwbc/robots/biped_wbc.hpp"
using namespace spwbc;
struct Bad : robots::BipedDescription {
  using Frames = wbc::FrameList<wbc::Frame<0>, wbc::Frame<6>, wbc::Frame<42>>;  // the biped has 21 bodies
};
wbc::Wbc<Bad, wbc::Formulation::RD, robots::BipedStack>* p = nullptr;
int main() { return p != nullptr; }
template class wbc::Wbc<Bad, wbc::Formulation::RD, robots::BipedStack>;
