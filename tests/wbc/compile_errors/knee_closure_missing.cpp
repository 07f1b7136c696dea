// expect: ParallelogramKnee<Thigh, First>: the loop set lacks its Closure
#include "spwbc/loops/parallelogram_knee.hpp"
using namespace spwbc;
// The knee's links are placed right (bodies 1..3 on a fixed thigh), but the loop set is built from
// another closure than the knee's RevoluteClosure<3, 1>.
using Knee = ParallelogramKnee<0, 1>;
using T = AppendLinks_t<Tree<Link<JointFixed, -1, Actuation::Unactuated>>, Knee::Links>;
using LS = LoopSet<T, RevoluteClosure<2, 1>>;
int main() {
  static LoopModel<LS> lm;
  Knee::addToLoopModel(lm, 0, ParallelogramKneeGeometry{});
  return 0;
}
