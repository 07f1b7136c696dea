#pragma once
/// @file sim_controllers.hpp
/// A small run-time interface over the controllers wbc::Wbc<D, F, Stack> for the simulation
/// example. The factories are defined where the controllers are compiled, once, in
/// spwbc_reference_controllers (reference_controllers.cpp), so the simulation never instantiates a
/// controller class (not even through an extern declaration). A virtual interface is fine here
/// (example code; not in include/).
#include <spwbc/robots/biped_wbc.hpp>
#include <spwbc/robots/humanoid_wbc.hpp>
#include <spwbc/wbc/controller.hpp>

#include <memory>

namespace spwbc::sim {

template <class D>
class SimController {
 public:
  using Refs = wbc::References<D>;
  using Output = wbc::WbcOutput<D>;
  virtual ~SimController() = default;
  virtual const char* name() const = 0;
  /// Gains of the body task (eq. 18) and of the open-contact (swing) task.
  virtual void setBodyGains(const wbc::PdGains& g) = 0;
  virtual void setSwingGains(const wbc::PdGains& g) = 0;
  /// Weights of the contact-wrench task (eq. 19) and of the loop-force minimisation within their
  /// level (negative: unchanged).
  virtual void setLevel2Weights(Scalar wrench, Scalar loop_force) = 0;
  /// HqpSettings::hot_start of every contact mode's HQP (false: the active-set warm start only).
  virtual void setHqpHotStart(bool on) = 0;
  /// One controller tick (wbc::Wbc::tick).
  virtual wbc::WbcStatus tick(const Vec<D::Tree::NQ>& q, const Vec<D::Tree::NV>& v, const Refs& ref, Output& out) = 0;
  /// Smallest friction-pyramid coefficient λ_c of the last tick's solution (≥ 0 by the QP's
  /// bounds; a negative value means a sole pulls on the ground).
  virtual Scalar minContactCoefficient() const = 0;
};

namespace detail {
/// The SimController of one wbc::Wbc type.
template <class Ctrl>
class SimControllerOf final : public SimController<typename Ctrl::Description> {
  using D = typename Ctrl::Description;

 public:
  SimControllerOf(const char* name, const Model<typename D::Tree>& model, const LoopModel<typename D::Loops>& loops,
                  const wbc::RobotParameters<D>& params)
      : name_(name), wbc_(std::make_unique<Ctrl>(model, loops, params)) {}
  const char* name() const override { return name_; }
  void setBodyGains(const wbc::PdGains& g) override {
    std::apply([&](auto&... t) { (setGains(t, g), ...); }, wbc_->tasks());
  }
  void setSwingGains(const wbc::PdGains& g) override {
    std::apply([&](auto&... t) { (setSwing(t, g), ...); }, wbc_->tasks());
  }
  void setLevel2Weights(Scalar wrench, Scalar loop_force) override {
    std::apply([&](auto&... t) { (setWeight(t, wrench, loop_force), ...); }, wbc_->tasks());
  }
  void setHqpHotStart(bool on) override {
    wbc_->forEachProblem([on](auto& p) { p.hqp.settings.hot_start = on; });
  }
  wbc::WbcStatus tick(const Vec<D::Tree::NQ>& q, const Vec<D::Tree::NV>& v, const typename Ctrl::Refs& ref,
                      typename Ctrl::Output& out) override {
    last_mode_ = ref.mode;
    return wbc_->tick(q, v, ref, out);
  }
  Scalar minContactCoefficient() const override {
    Scalar m = 0;
    [&]<int... M>(std::integer_sequence<int, M...>) {
      ((last_mode_ == M && Ctrl::template Problem<M>::NF > 0 ? (m = wbc_->template problem<M>().lambda_c.minCoeff(), 0) : 0), ...);
    }(std::make_integer_sequence<int, D::Modes::N>{});
    return m;
  }

 private:
  template <class T>
  static void setGains(T& t, const wbc::PdGains& g) {
    if constexpr (requires { T::frame; }) t.gains = g;  // the body task(s)
  }
  template <class T>
  static void setSwing(T& t, const wbc::PdGains& g) {
    if constexpr (std::is_same_v<T, wbc::OpenContactTracking>) t.gains = g;
  }
  template <class T>
  static void setWeight(T& t, Scalar wrench, Scalar loop_force) {
    if constexpr (std::is_same_v<T, wbc::ContactWrenchTracking>) {
      if (wrench >= 0) t.weight = wrench;
    } else if constexpr (std::is_same_v<T, wbc::LoopForceMinimisation>) {
      if (loop_force >= 0) t.weight = loop_force;
    }
  }
  const char* name_;
  std::unique_ptr<Ctrl> wbc_;
  int last_mode_ = 0;
};
}  // namespace detail

/// The controller wbc::Wbc<D, F, Stack> behind the interface. Only declared here: it is defined
/// and explicitly instantiated for the reference robots in the reference controllers' translation
/// units (examples/reference_controllers/reference_controllers.cpp), where the controller classes
/// are instantiated, so a user of the interface never instantiates one.
template <class D, wbc::Formulation F, class Stack>
std::unique_ptr<SimController<D>> makeSimController(const char* name, const Model<typename D::Tree>& model,
                                                    const LoopModel<typename D::Loops>& loops,
                                                    const wbc::RobotParameters<D>& params);

}  // namespace spwbc::sim
