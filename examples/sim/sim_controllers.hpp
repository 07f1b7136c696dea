#pragma once
/// @file sim_controllers.hpp
/// A small run-time interface over the controllers wbc::Wbc<D, F, Stack> for the simulation
/// example (factories in sim_controllers.cpp; the controllers are compiled once, in
/// spwbc_reference_controllers). A virtual interface is fine here (example code; not in include/).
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
  const char* name_;
  std::unique_ptr<Ctrl> wbc_;
  int last_mode_ = 0;
};
}  // namespace detail

}  // namespace spwbc::sim
