#pragma once
/// @file sim_controllers.hpp
/// A small run-time interface over the three controllers of robots/biped_wbc.hpp for the example
/// biped_sim. Each controller is instantiated in its own translation unit (controller_rd.cpp,
/// controller_fd.cpp, controller_dmc.cpp): one controller type instantiates four HQPs and takes
/// minutes of compiler time, so they compile in parallel and an edit of biped_sim.cpp does not
/// recompile them. A virtual interface is fine here (example code; not in include/).
#include <spwbc/robots/biped_wbc.hpp>

#include <memory>

namespace spwbc::sim {

class SimController {
 public:
  virtual ~SimController() = default;
  virtual const char* name() const = 0;
  /// Gains and weights (change before the first tick).
  virtual wbc::WbcSettings& settings() = 0;
  /// One controller tick (robots::BipedWbc::tick / BipedDmc::tick).
  virtual wbc::WbcStatus tick(const Vec<39>& q, const Vec<34>& v, const wbc::WbcReferences& ref,
                              robots::WbcOutput& out) = 0;
  /// DMC: the mapped motor torques of the last tick exceeded a motor limit (WbcOutput::tau is then
  /// unclamped). FD / RD bound the motor torques in the QP (eq. 16): always false.
  virtual bool motorLimitExceeded() const { return false; }
  /// Smallest friction-pyramid coefficient λ_c of the double-support problem's last solution
  /// (≥ 0 by the QP's bounds; a negative value is the known HQP warm-start issue: it means the
  /// sole pulls on the ground).
  virtual Scalar minContactCoefficient() const = 0;
};

// Heap-allocated at start-up (the controllers are a few MB with their HQP workspaces).
std::unique_ptr<SimController> makeRdController(const robots::BipedModel& model, const robots::BipedLoopModel& loops);
std::unique_ptr<SimController> makeFdController(const robots::BipedModel& model, const robots::BipedLoopModel& loops);
std::unique_ptr<SimController> makeDmcController(const robots::BipedModel& model);

}  // namespace spwbc::sim
