// expect: a contact of the description is on a frame id that is not in Frames
#include "spwbc/robots/biped_wbc.hpp"
using namespace spwbc;
struct Bad : robots::BipedDescription {
  using Contacts = wbc::ContactList<wbc::PolygonContact<1, 4>, wbc::PolygonContact<5, 4>>;  // 3 frames
};
template class wbc::Wbc<Bad, wbc::Formulation::RD, robots::BipedStack>;
int main() { return 0; }
