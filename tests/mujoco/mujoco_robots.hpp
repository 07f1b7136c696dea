#pragma once
// The reference robots as parameters of the MuJoCo cross-checks (typed tests in tests/mujoco,
// tests/loops_mujoco, tests/hardware): the spwbc model and loops, the generated MJCF, the
// configurations the MJCF is built around, and the contact description. Plus the helpers every
// such test needs: loading the MJCF with the state map, random closed configurations.
#include <mujoco/mujoco.h>

#include <memory>
#include <random>
#include <string>

#include "mujoco_state.hpp"
#include "random_state.hpp"
#include "spwbc/robots/biped_loops.hpp"
#include "spwbc/robots/humanoid_loops.hpp"

namespace spwbc::test {

struct BipedRobot {
  using Tree = robots::BipedTree;
  using Loops = robots::BipedLoops;
  static constexpr const char* kName = "biped";
  static constexpr int kFeet[2] = {robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  static std::string mjcf() { return SPWBC_BIPED_MJCF; }
  static Model<Tree> model() { return robots::makeBipedModel(); }
  static LoopModel<Loops> loops(const Model<Tree>& m) { return robots::makeBipedLoopModel(m); }
  /// MuJoCo's qpos0 of the MJCF (root body pos / quat, every joint zero).
  static Vec<Tree::NQ> qpos0() { return robots::bipedStandingConfiguration(); }
  /// The MJCF's "stand" keyframe.
  static Vec<Tree::NQ> stand(const Model<Tree>&, const LoopModel<Loops>&) { return robots::bipedStandingConfiguration(); }
  static robots::BipedGeometry geometry() { return robots::bipedGeometry(); }
};

struct HumanoidRobot {
  using Tree = robots::HumanoidTree;
  using Loops = robots::HumanoidLoops;
  static constexpr const char* kName = "humanoid";
  static constexpr int kFeet[2] = {robots::HumanoidBodies::foot[0], robots::HumanoidBodies::foot[1]};
  static std::string mjcf() { return SPWBC_HUMANOID_MJCF; }
  static Model<Tree> model() { return robots::makeHumanoidModel(); }
  static LoopModel<Loops> loops(const Model<Tree>& m) { return robots::makeHumanoidLoopModel(m); }
  static Vec<Tree::NQ> qpos0() { return robots::humanoidNeutralConfiguration(); }
  static Vec<Tree::NQ> stand(const Model<Tree>& m, const LoopModel<Loops>& lm) {
    auto data = std::make_unique<Data<Tree>>();
    auto ld = std::make_unique<LoopData<Loops>>();
    Vec<Tree::NQ> q = qpos0();
    EXPECT_TRUE(robots::humanoidStandingConfiguration(m, lm, *data, *ld, q).ok());
    return q;
  }
  static robots::HumanoidGeometry geometry() { return robots::humanoidGeometry(); }
};

/// A closed configuration near `q_ref` (closed): the base and every serial joint moved by up to
/// `range` [rad, m], then the parallel coordinates solved by the inverse position solver (eq. 7).
/// Returns false if the solver failed (q unchanged then).
template <class LS, class URBG>
bool randomClosedConfiguration(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                               const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q_ref, URBG& rng,
                               Vec<LS::NQ>& q, Scalar range = 0.3) {
  using Tree = typename LS::Tree;
  Vec<Tree::NV> dv = randomVector<Tree::NV>(rng, range);
  for (int k : Tree::parallel_v) dv[k] = 0;
  Vec<Tree::NQ> qt;
  integrate(model, q_ref, dv, qt);
  if (!solveInversePosition(model, data, lm, ld, qt).ok()) return false;
  q = qt;
  return true;
}

/// A loaded MJCF of robot R with its state map; ok() false (and error()) on any failure.
template <class R>
struct MujocoRobot {
  using Tree = typename R::Tree;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  sim::MujocoStateMap<Tree> map;
  std::string error;
  MujocoRobot(const Model<Tree>& model) {
    char err[1024] = "";
    m = mj_loadXML(R::mjcf().c_str(), nullptr, err, sizeof(err));
    if (!m) {
      error = "mj_loadXML(" + R::mjcf() + "): " + err;
      return;
    }
    d = mj_makeData(m);
    map.init(m, model, &error);
  }
  ~MujocoRobot() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;
  bool ok() const { return m && d && error.empty(); }
  /// MuJoCo id of the equality named after loop l of lm.
  template <class LS>
  int equality(const LoopModel<LS>& lm, int l) const {
    return mj_name2id(m, mjOBJ_EQUALITY, lm.names[std::size_t(l)]);
  }
};

using ReferenceRobots = ::testing::Types<BipedRobot, HumanoidRobot>;

/// Names the typed tests after the robot.
struct RobotName {
  template <class R>
  static std::string GetName(int) { return R::kName; }
};

}  // namespace spwbc::test
