// FD-WBC behind the SimController interface (own translation unit: see sim_controllers.hpp).
#include "sim_controllers.hpp"

namespace spwbc::sim {
namespace {
class FdController final : public SimController {
 public:
  FdController(const robots::BipedModel& model, const robots::BipedLoopModel& loops) : wbc_(model, loops) {}
  const char* name() const override { return "fd"; }
  wbc::WbcSettings& settings() override { return wbc_.settings; }
  wbc::WbcStatus tick(const Vec<39>& q, const Vec<34>& v, const wbc::WbcReferences& ref,
                      robots::WbcOutput& out) override {
    return wbc_.tick(q, v, ref, out);
  }
  Scalar minContactCoefficient() const override { return wbc_.ds.lambda_c.minCoeff(); }

 private:
  robots::BipedFdWbc wbc_;
};
}  // namespace

std::unique_ptr<SimController> makeFdController(const robots::BipedModel& model, const robots::BipedLoopModel& loops) {
  return std::make_unique<FdController>(model, loops);
}

}  // namespace spwbc::sim
