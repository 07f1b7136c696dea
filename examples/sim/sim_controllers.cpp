// The six (robot, formulation) controllers behind the SimController interface. The controllers
// themselves are compiled once in spwbc_reference_controllers (extern templates here).
#include "sim_controllers.hpp"
#include "sim_robots.hpp"

namespace spwbc::sim {
namespace {
template <class R, wbc::Formulation F>
std::unique_ptr<SimController<typename R::Description>> make(const char* name, const Model<typename R::Tree>& model,
                                                              const LoopModel<typename R::Description::Loops>& loops,
                                                              const wbc::RobotParameters<typename R::Description>& params) {
  return std::make_unique<detail::SimControllerOf<wbc::Wbc<typename R::Description, F, typename R::Stack>>>(name, model,
                                                                                                         loops, params);
}
}  // namespace

#define SPWBC_SIM_FACTORY(robot, F, name)                                                                              \
  std::unique_ptr<SimController<robot##Robot::Description>> make##robot##F(                                            \
      const Model<robot##Robot::Tree>& model, const LoopModel<robot##Robot::Description::Loops>& loops,                \
      const wbc::RobotParameters<robot##Robot::Description>& params) {                                                 \
    return make<robot##Robot, wbc::Formulation::F>(name, model, loops, params);                                        \
  }
SPWBC_SIM_FACTORY(biped, RD, "rd")
SPWBC_SIM_FACTORY(biped, FD, "fd")
SPWBC_SIM_FACTORY(biped, DMC, "dmc")
SPWBC_SIM_FACTORY(humanoid, RD, "rd")
SPWBC_SIM_FACTORY(humanoid, FD, "fd")
SPWBC_SIM_FACTORY(humanoid, DMC, "dmc")
#undef SPWBC_SIM_FACTORY

}  // namespace spwbc::sim
