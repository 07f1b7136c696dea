// expect: every ContactMode must list one flag per contact of the ContactList
#include "spwbc/robots/biped_wbc.hpp"
using namespace spwbc;
struct Bad : robots::BipedDescription {
  using Modes = wbc::ModeList<wbc::ContactMode<true, true>, wbc::ContactMode<true>>;
};
template class wbc::Wbc<Bad, wbc::Formulation::RD, robots::BipedStack>;
int main() { return 0; }
