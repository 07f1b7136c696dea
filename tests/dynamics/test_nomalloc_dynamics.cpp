// No-heap proof for every dynamics algorithm on the reference biped: Eigen's runtime malloc check
// (EIGEN_RUNTIME_NO_MALLOC + set_is_malloc_allowed(false)) and a counting global operator new.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "biped_runtime_axis_tree.hpp"
#include "random_state.hpp"
#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

using namespace spwbc;
using namespace spwbc::test;

TEST(NoMalloc, EveryDynamicsAlgorithm) {
  static const auto model = robots::makeBipedModel();
  static robots::BipedData data;
  static const auto rt_model = makeBipedRuntimeAxisModel();  // the run-time-axis joints' kernels
  static Data<BipedRuntimeAxisTree> rt_data;
  std::mt19937 rng(kSeed);
  Vec<39> q, q1;
  randomConfiguration(model, rng, q);
  const Vec<34> v = randomVector<34>(rng), a = randomVector<34>(rng);
  Vec<34> dq;
  Mat<6, 34> J;
  Mat<3, 34> Jp;
  Scalar sink = 0;
  long allocations = -1;
  {
    NoMallocScope guard;
    for (int rep = 0; rep < 3; ++rep) {
      randomConfiguration(model, rng, q);
      integrate(model, q, v, q1);
      difference(model, q, q1, dq);
      normalize(model, q1);
      neutral(model, q1);
      forwardKinematics(model, data, q);
      forwardKinematics(model, data, q, v);
      forwardKinematics(model, data, q, v, a);
      computeJointJacobians(model, data, q);
      for (ReferenceFrame f : {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
        getFrameJacobian(model, data, 6, SE3(), f, J);
        sink += J.sum();
      }
      getPointJacobian(model, data, 16, Vector3(0.1, 0.0, -0.06), Jp);
      computeBiasAccelerations(model, data, q, v);
      sink += frameBiasAcceleration(model, data, 6, SE3(), ReferenceFrame::LocalWorldAligned).sum();
      sink += pointBiasAcceleration(model, data, 16, Vector3(0.1, 0.0, -0.06)).sum();
      sink += rnea(model, data, q, v, a).sum();
      sink += nonLinearEffects(model, data, q, v).sum();
      sink += computeGeneralizedGravity(model, data, q).sum();
      sink += crba(model, data, q).sum();
      computeAllTerms(model, data, q, v);
      computeAllTerms(rt_model, rt_data, q, v);
      sink += rnea(rt_model, rt_data, q, v, a).sum() + rt_data.M.sum();
      sink += data.M.sum() + data.nle.sum();
      sink += centerOfMass(model, data, q).sum();
      sink += jacobianCenterOfMass(model, data, q).sum();
      sink += totalMass(model);
    }
    allocations = guard.allocations();
  }
  std::printf("[ nomalloc ] dynamics algorithms: %ld operator new calls (checksum %g)\n", allocations, sink);
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoMalloc, CounterAndEigenGuardAreLive) {
  // The guard must be able to fail: an allocation inside the scope is counted.
  long n = 0;
  {
    NoMallocScope guard;
    Eigen::internal::set_is_malloc_allowed(true);  // allow Eigen so that only the counter sees it
    // a direct call of the replaceable ::operator new: unlike a new-expression, the compiler may
    // not elide it (Clang removes a `new int` whose pointer is only deleted)
    void* volatile p = ::operator new(sizeof(int));
    n = guard.allocations();
    ::operator delete(p);
  }
  EXPECT_EQ(n, 1);
}
