// The generated headers compile under the strict header flags (tests/codegen/CMakeLists.txt).
// Two headers cover every construct the generator emits: the biped (free-flyer, revolute and
// spherical joints, spherical closures, contact polygons) and ball_weld (fixed root, weld closure,
// joint offsets, sites); every generated function is inline, so including them checks them all.
#include "ball_weld.hpp"
#include "gen_biped.hpp"

int spwbc_codegen_strict_marker() { return gen_biped::MujocoIndex::qpos[0] + ball_weld::Frames::NF; }
