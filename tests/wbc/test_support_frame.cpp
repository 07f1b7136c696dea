// The support frame and StanceAnchor (wbc/support_frame.hpp) on hand-placed sole poses: the
// expected frames are written from the geometry (midpoints, mean headings, rigid motions), not
// from the header's formulas.
#include <gtest/gtest.h>

#include <spwbc/robots/biped_wbc.hpp>
#include <spwbc/wbc/support_frame.hpp>

#include "alloc_counter.hpp"

#include <cmath>

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_support_frame {

using namespace spwbc;
using namespace spwbc::robots;
using D = BipedDescription;

struct Soles {
  BipedData data;
  wbc::RobotParameters<D> params = bipedParameters();
  Vector3 c = params.frame_placement[1].p;  // sole centre in the foot body (the same for both feet)
  // Puts sole s's centre at p with the sole axes R (writes the foot body pose the placement implies).
  void place(int s, const Matrix3& R, const Vector3& p) {
    data.oMi[std::size_t(BipedBodies::foot[s])] = SE3(R, p - R * c);
  }
};

Matrix3 rotY(Scalar a) { return Eigen::AngleAxisd(a, Vector3::UnitY()).toRotationMatrix(); }

constexpr std::array<bool, 2> kBoth{true, true};

TEST(SupportFrame, MidpointAndMeanHeading) {
  Soles f;
  // Headings 0.2 and 0.4 rad, both soles pitched by 0.1 rad (equal projected lengths): ψ = 0.3.
  f.place(0, rotZ(0.2) * rotY(0.1), Vector3(0.0, 0.1, 0.02));
  f.place(1, rotZ(0.4) * rotY(0.1), Vector3(0.2, -0.1, 0.0));
  SE3 S;
  ASSERT_TRUE(wbc::supportFrame<D>(f.data, f.params, kBoth, S));
  EXPECT_LT((S.p - Vector3(0.1, 0.0, 0.01)).norm(), 1e-14);
  EXPECT_LT((S.R - rotZ(0.3)).norm(), 1e-14);  // z stays world-up whatever the soles' tilt
  // One sole: its own centre and heading.
  ASSERT_TRUE(wbc::supportFrame<D>(f.data, f.params, {false, true}, S));
  EXPECT_LT((S.p - Vector3(0.2, -0.1, 0.0)).norm(), 1e-14);
  EXPECT_LT((S.R - rotZ(0.4)).norm(), 1e-14);
}

TEST(SupportFrame, UndefinedSupportIsRefused) {
  Soles f;
  f.place(0, rotZ(0.0), Vector3(0, 0.1, 0));
  f.place(1, rotZ(3.14159265358979323846), Vector3(0, -0.1, 0));  // opposite headings cancel
  SE3 S(rotZ(1.0), Vector3(1, 2, 3));
  EXPECT_FALSE(wbc::supportFrame<D>(f.data, f.params, kBoth, S));
  EXPECT_FALSE(wbc::supportFrame<D>(f.data, f.params, {false, false}, S));  // nothing closed
  EXPECT_EQ(S.p, Vector3(1, 2, 3));  // untouched
  wbc::StanceAnchor<D> anchor;
  wbc::FrameReference ref;
  ref.p = Vector3(4, 5, 6);
  EXPECT_FALSE(anchor.apply(f.data, f.params, ref));  // nothing captured
  EXPECT_EQ(ref.p, Vector3(4, 5, 6));
}

TEST(StanceAnchor, FollowsRigidMotionsOfTheFeet) {
  Soles f;
  f.place(0, rotZ(0.05), Vector3(0.01, 0.1, 0.0));
  f.place(1, rotZ(-0.05), Vector3(-0.01, -0.1, 0.0));
  const SE3 pelvis(rotY(0.05), Vector3(0.03, 0.0, 0.75));
  wbc::StanceAnchor<D> anchor;
  ASSERT_TRUE(anchor.capture(f.data, f.params, kBoth, pelvis));
  wbc::FrameReference ref;
  ASSERT_TRUE(anchor.apply(f.data, f.params, ref));  // same feet: the captured pose
  EXPECT_LT((ref.p - pelvis.p).norm(), 1e-14);
  EXPECT_LT((ref.R - pelvis.R).norm(), 1e-14);
  // Both feet moved by one rigid motion T (yaw 0.7 rad about z, then a shift): the reference is T · pelvis.
  const SE3 T(rotZ(0.7), Vector3(1.0, -2.0, 0.0));
  f.place(0, T.R * rotZ(0.05), T.R * Vector3(0.01, 0.1, 0.0) + T.p);
  f.place(1, T.R * rotZ(-0.05), T.R * Vector3(-0.01, -0.1, 0.0) + T.p);
  {
    test::NoMallocScope guard;  // per tick in a controller loop: no heap
    ASSERT_TRUE(anchor.apply(f.data, f.params, ref));
    EXPECT_EQ(guard.allocations(), 0);
  }
  const SE3 expected = T * pelvis;
  EXPECT_LT((ref.p - expected.p).norm(), 1e-13);
  EXPECT_LT((ref.R - expected.R).norm(), 1e-14);
  // The stance widened symmetrically by 4 cm and the toes turned out symmetrically: the pelvis
  // stays where it was over the midpoint, with its heading.
  f.place(0, rotZ(0.15), Vector3(0.01, 0.12, 0.0));
  f.place(1, rotZ(-0.15), Vector3(-0.01, -0.12, 0.0));
  ASSERT_TRUE(anchor.apply(f.data, f.params, ref));
  EXPECT_LT((ref.p - pelvis.p).norm(), 1e-14);
  EXPECT_LT((ref.R - pelvis.R).norm(), 1e-14);
}

}  // namespace test_support_frame
