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

// The simulation example's run-time interface (examples/sim/sim_controllers.hpp) of this robot's
// three controllers: defined here, where the classes are instantiated.
#include "sim_controllers.hpp"

namespace spwbc::sim {
#define SPWBC_SIM_FACTORY(robot, F, name)                                                                          \
  std::unique_ptr<SimController<SPWBC_ROBOT(Description)>> SPWBC_CAT(make, SPWBC_CAT(robot, F))(                  \
      const Model<SPWBC_ROBOT(Description)::Tree>& model, const LoopModel<SPWBC_ROBOT(Description)::Loops>& loops, \
      const wbc::RobotParameters<SPWBC_ROBOT(Description)>& params) {                                              \
    return std::make_unique<detail::SimControllerOf<wbc::Wbc<SPWBC_ROBOT(Description), wbc::Formulation::F,      \
                                                             SPWBC_ROBOT(Stack)>>>(name, model, loops, params);    \
  }
SPWBC_SIM_FACTORY(SPWBC_REFERENCE_ROBOT_LOWER, RD, "rd")
SPWBC_SIM_FACTORY(SPWBC_REFERENCE_ROBOT_LOWER, FD, "fd")
SPWBC_SIM_FACTORY(SPWBC_REFERENCE_ROBOT_LOWER, DMC, "dmc")
#undef SPWBC_SIM_FACTORY
}  // namespace spwbc::sim
