#pragma once
/// @file friction_pyramid.hpp
/// Friction pyramid of eq. 15: at each sole vertex the force is f = Σ_j λ_j β_j with the four
/// edges β_j = n + μ t_j (n the ground normal, t_j = ±x, ±y of the ground) and 0 ≤ λ_j ≤ λ̄.
/// Flat ground, normal +z.
#include <array>

#include "spwbc/config.hpp"

namespace spwbc::wbc {

/// E^bas of eq. 19 transposed: the 3×4 matrix whose columns are the pyramid edges β_j.
inline Mat<3, 4> pyramidBasis(Scalar mu) {
  Mat<3, 4> B;
  B << mu, -mu, 0, 0,
       0, 0, mu, -mu,
       1, 1, 1, 1;
  return B;
}

}  // namespace spwbc::wbc
