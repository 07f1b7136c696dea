// One reference robot's three controllers, explicitly instantiated: compiled once per robot with
// SPWBC_REFERENCE_ROBOT = Biped or Humanoid (CMakeLists.txt). The three formulations share one
// translation unit because they share most of their instantiations (model, kinematics fill,
// tasks, QP kernels): measured in docs/benchmarks.md (compile cost).
#define SPWBC_REFERENCE_CONTROLLERS_INSTANTIATE
#include "reference_controllers.hpp"

#define SPWBC_CAT2(a, b) a##b
#define SPWBC_CAT(a, b) SPWBC_CAT2(a, b)
#define SPWBC_ROBOT(suffix) spwbc::robots::SPWBC_CAT(SPWBC_REFERENCE_ROBOT, suffix)

template class spwbc::wbc::Wbc<SPWBC_ROBOT(Description), spwbc::wbc::Formulation::RD, SPWBC_ROBOT(Stack)>;
template class spwbc::wbc::Wbc<SPWBC_ROBOT(Description), spwbc::wbc::Formulation::FD, SPWBC_ROBOT(Stack)>;
template class spwbc::wbc::Wbc<SPWBC_ROBOT(Description), spwbc::wbc::Formulation::DMC, SPWBC_ROBOT(Stack)>;
