#pragma once
/// @file description.hpp
/// The compile-time description of a robot that the whole-body controllers (wbc/controller.hpp)
/// read. A description is a plain struct of types:
///
///   struct MyRobot {
///     using Tree     = MyTree;                                   // spanning tree (model/tree.hpp)
///     using Loops    = MyLoops;                                  // LoopSet<MyTree, closures...>
///     using Frames   = FrameList<Frame<0>, Frame<6>, Frame<16>>; // operational frames: id = position
///     using Contacts = ContactList<PolygonContact<1, 4>, PolygonContact<2, 4>>;  // on frames 1, 2
///     using Modes    = ModeList<ContactMode<1, 1>, ContactMode<1, 0>, ContactMode<0, 1>, ContactMode<0, 0>>;
///   };
///
/// plus run-time parameters (RobotParameters: frame placements, contact vertices, friction).
/// The base / serial / parallel / actuated / passive partition of the formulations is the tree's
/// (Link<Joint, parent, Actuation, Mechanism>). Every size the controllers need (contact
/// dimensions per mode, pyramid coefficients, frame count) is a `static constexpr` here, so each
/// contact mode gets its own fixed-size HQP (Table V).
///
/// Contacts: a PolygonContact is a flat patch (a sole) with NVert vertices given in its frame; it
/// transmits a 6-D wrench, its no-slip condition (eq. 17) holds the whole frame still (6 rows)
/// and each vertex carries a friction pyramid (eq. 15). A PointContact transmits a 3-D force at
/// its frame origin (3 rows). The contact normal is the contact frame's z axis, so slopes and
/// walls are contacts whose frame is tilted.
#include <array>
#include <cstddef>
#include <tuple>

#include "spwbc/loops/loop_set.hpp"
#include "spwbc/spatial.hpp"

namespace spwbc::wbc {

/// An operational frame rigidly attached to body `Body` (Pinocchio's frames); its placement in the
/// body frame is a run-time parameter (RobotParameters::frame_placement).
template <int Body>
struct Frame {
  static_assert(Body >= 0, "Frame<Body>: the body index must be >= 0 (a body of the tree)");
  static constexpr int body = Body;
};

/// The operational frames of a robot; a frame's id is its position in the list.
template <class... F>
struct FrameList {
  static constexpr int N = int(sizeof...(F));
  static constexpr std::array<int, std::size_t(N)> body{F::body...};
};

enum class ContactKind : std::uint8_t { Polygon, Point };

/// A flat contact patch with NVert vertices on frame FrameId (6-D wrench, 4 pyramid edges per vertex).
template <int FrameId, int NVert>
struct PolygonContact {
  static_assert(NVert >= 3, "PolygonContact: a contact polygon needs at least 3 vertices");
  static_assert(FrameId >= 0, "PolygonContact: the frame id must be >= 0");
  static constexpr ContactKind kind = ContactKind::Polygon;
  static constexpr int frame = FrameId;
  static constexpr int nvert = NVert;
  static constexpr int dim = 6;  ///< rows of its no-slip and wrench tasks
};

/// A point contact at the origin of frame FrameId (3-D force, one friction pyramid).
template <int FrameId>
struct PointContact {
  static_assert(FrameId >= 0, "PointContact: the frame id must be >= 0");
  static constexpr ContactKind kind = ContactKind::Point;
  static constexpr int frame = FrameId;
  static constexpr int nvert = 1;
  static constexpr int dim = 3;
};

/// Pyramid edges per vertex (eq. 15: β_j = n ± μ t_x, n ± μ t_y).
inline constexpr int kPyramidEdges = 4;
/// Largest number of vertices of one contact (RobotParameters::vertices storage).
inline constexpr int kMaxContactVertices = 8;

template <class... C>
struct ContactList {
  static constexpr int N = int(sizeof...(C));
  static constexpr std::array<int, std::size_t(N)> frame{C::frame...};
  static constexpr std::array<int, std::size_t(N)> nvert{C::nvert...};
  static constexpr std::array<int, std::size_t(N)> dim{C::dim...};
  static constexpr std::array<ContactKind, std::size_t(N)> kind{C::kind...};
  static_assert(((C::nvert <= kMaxContactVertices) && ...), "a contact has more than kMaxContactVertices vertices");
};

/// Which contacts of the ContactList are closed (true) in this mode, in ContactList order.
template <bool... Active>
struct ContactMode {
  static constexpr int N = int(sizeof...(Active));
  static constexpr std::array<bool, std::size_t(N)> active{Active...};
};

/// The contact modes of a robot (each its own fixed-size HQP); a mode's id is its position.
template <class... M>
struct ModeList {
  static constexpr int N = int(sizeof...(M));
  template <int i>
  using At = std::tuple_element_t<std::size_t(i), std::tuple<M...>>;
};

/// The two-foot modes of a biped, in the order of the paper's Table V: double support, left
/// support, right support, no support (contacts 0 = left sole, 1 = right sole).
using BipedalModes = ModeList<ContactMode<true, true>, ContactMode<true, false>, ContactMode<false, true>,
                              ContactMode<false, false>>;

template <class D>
concept RobotDescription = requires {
  typename D::Tree;
  typename D::Loops;
  typename D::Frames;
  typename D::Contacts;
  typename D::Modes;
};

namespace detail {
template <class Modes, int NC, std::size_t... I>
constexpr bool modesMatch(std::index_sequence<I...>) {
  return ((Modes::template At<int(I)>::N == NC) && ...);
}
template <class D>
constexpr bool frameBodiesExist() {
  for (int b : D::Frames::body)
    if (b >= D::Tree::NB) return false;
  return true;
}
template <class D>
constexpr bool contactFramesExist() {
  for (int f : D::Contacts::frame)
    if (f >= D::Frames::N) return false;
  return true;
}
}  // namespace detail

/// Checks of a description with a sentence each (instantiated by every controller).
template <RobotDescription D>
struct DescriptionChecks {
  static_assert(std::is_same_v<typename D::Loops::Tree, typename D::Tree>,
                "the description's Loops must be a LoopSet of the description's Tree");
  static_assert(D::Tree::NV_BASE == 6, "the whole-body controllers are for floating-base robots (body 0 a free-flyer)");
  static_assert(detail::frameBodiesExist<D>(), "a Frame<Body> of the description names a body that is not in the tree");
  static_assert(detail::contactFramesExist<D>(), "a contact of the description is on a frame id that is not in Frames");
  static_assert(D::Modes::N >= 1, "the description needs at least one contact mode");
  static_assert(detail::modesMatch<typename D::Modes, D::Contacts::N>(std::make_index_sequence<std::size_t(D::Modes::N)>{}),
                "every ContactMode must list one flag per contact of the ContactList");
  static constexpr bool ok = true;
};

/// Run-time parameters of a description: frame placements (body ← frame) and names, contact
/// vertices (in the contact frame; the frame's z is the contact normal) and friction μ.
template <RobotDescription D>
struct RobotParameters {
  static constexpr int NF = D::Frames::N, NCT = D::Contacts::N;
  std::array<SE3, std::size_t(NF)> frame_placement{};
  std::array<const char*, std::size_t(NF)> frame_name{};
  std::array<std::array<Vector3, kMaxContactVertices>, std::size_t(NCT)> vertices{};
  std::array<Scalar, std::size_t(NCT)> friction{};

  RobotParameters() {
    for (auto& n : frame_name) n = "";
    for (auto& c : vertices)
      for (auto& x : c) x.setZero();
    for (auto& m : friction) m = 0.6;
  }
};

/// World placement oMf of operational frame `f` of D: the placement of the frame's body in `data`
/// (a Data of D::Tree after forward kinematics) times the frame's placement in `params`.
template <RobotDescription D, class TreeData>
SE3 framePlacement(const TreeData& data, const RobotParameters<D>& params, int f) {
  return data.oMi[std::size_t(D::Frames::body[std::size_t(f)])] * params.frame_placement[std::size_t(f)];
}

}  // namespace spwbc::wbc
