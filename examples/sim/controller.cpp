// One (robot, formulation) controller behind the SimController interface: compiled once per pair
// with SPWBC_SIM_ROBOT (biped, humanoid) and SPWBC_SIM_FORMULATION (RD, FD, DMC); see
// sim_controllers.hpp and robots.hpp.
#include "sim_controllers.hpp"
#include "sim_robots.hpp"

#define SPWBC_CAT2(a, b) a##b
#define SPWBC_CAT(a, b) SPWBC_CAT2(a, b)

namespace spwbc::sim {

using Robot = SPWBC_CAT(SPWBC_SIM_ROBOT, Robot);
using D = Robot::Description;
using Ctrl = wbc::Wbc<D, wbc::Formulation::SPWBC_SIM_FORMULATION, Robot::Stack>;

}  // namespace spwbc::sim

// The controller itself, explicitly instantiated here: bench_rd_vs_fd links these objects and sees
// the types as extern templates (sim_robots.hpp), so each controller compiles once per build.
template class spwbc::wbc::Wbc<spwbc::sim::D, spwbc::wbc::Formulation::SPWBC_SIM_FORMULATION, spwbc::sim::Robot::Stack>;

namespace spwbc::sim {

std::unique_ptr<SimController<D>> SPWBC_CAT(make, SPWBC_CAT(SPWBC_SIM_ROBOT, SPWBC_SIM_FORMULATION))(
    const Model<D::Tree>& model, const LoopModel<D::Loops>& loops, const wbc::RobotParameters<D>& params) {
  return std::make_unique<detail::SimControllerOf<Ctrl>>(SPWBC_SIM_NAME,
                                                         model, loops, params);
}

}  // namespace spwbc::sim
