// DMC behind the SimController interface (own translation unit: see sim_controllers.hpp).
#include "sim_controllers.hpp"

namespace spwbc::sim {
namespace {
class DmcController final : public SimController {
 public:
  explicit DmcController(const robots::BipedModel& model) : dmc_(model) {}
  const char* name() const override { return "dmc"; }
  wbc::WbcSettings& settings() override { return dmc_.settings; }
  wbc::WbcStatus tick(const Vec<39>& q, const Vec<34>& v, const wbc::WbcReferences& ref,
                      robots::WbcOutput& out) override {
    return dmc_.tick(q, v, ref, out);
  }
  bool motorLimitExceeded() const override { return dmc_.motor_limit_exceeded; }
  Scalar minContactCoefficient() const override { return dmc_.ds.lambda_c.minCoeff(); }

 private:
  robots::BipedDmc dmc_;
};
}  // namespace

std::unique_ptr<SimController> makeDmcController(const robots::BipedModel& model) {
  return std::make_unique<DmcController>(model);
}

}  // namespace spwbc::sim
