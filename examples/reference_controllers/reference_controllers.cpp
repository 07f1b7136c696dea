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
template <class D, wbc::Formulation F, class Stack>
std::unique_ptr<SimController<D>> makeSimController(const char* name, const Model<typename D::Tree>& model,
                                                    const LoopModel<typename D::Loops>& loops,
                                                    const wbc::RobotParameters<D>& params) {
  return std::make_unique<detail::SimControllerOf<wbc::Wbc<D, F, Stack>>>(name, model, loops, params);
}
#define SPWBC_SIM_FACTORY(F)                                                                                  \
  template std::unique_ptr<SimController<SPWBC_ROBOT(Description)>>                                         \
  makeSimController<SPWBC_ROBOT(Description), wbc::Formulation::F, SPWBC_ROBOT(Stack)>(                      \
      const char*, const Model<SPWBC_ROBOT(Description)::Tree>&, const LoopModel<SPWBC_ROBOT(Description)::Loops>&, \
      const wbc::RobotParameters<SPWBC_ROBOT(Description)>&);
SPWBC_SIM_FACTORY(RD)
SPWBC_SIM_FACTORY(FD)
SPWBC_SIM_FACTORY(DMC)
#undef SPWBC_SIM_FACTORY
}  // namespace spwbc::sim
