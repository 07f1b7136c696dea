// expect: Ankle2RSS1U<Shank, First>: its six Links must be bodies First .. First+5 of the tree
#include "spwbc/loops/ankle_2rss1u.hpp"
using namespace spwbc;
// A fixed shank (body 0) and a spacer (body 1): the links of Ankle2RSS1U<0, 1> land at bodies 2..7,
// so their parent indices (relative to First = 1) point at the wrong bodies.
using Ankle = Ankle2RSS1U<0, 1>;
using T = AppendLinks_t<Tree<Link<JointFixed, -1, Actuation::Unactuated>, Link<JointRevolute, 0>>, Ankle::Links>;
int main() {
  static Model<T> m;
  Ankle::addToModel(m, Ankle2RSS1UGeometry{});
  return 0;
}
