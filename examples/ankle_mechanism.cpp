// A 2RSS-1U ankle alone (loops/ankle_2rss1u.hpp, the reference biped's geometry): sweeps the
// workspace pitch -50…30°, roll ±25°, solves SPIK with the generic loop solver (warm-started along
// the sweep) and checks it against the Zhou & Tsagarakis closed form; prints a summary and writes a
// CSV of motor angles, actuator-Jacobian conditioning and the torque map.
//
//   ankle_mechanism [out.csv]            (default ankle_workspace.csv)
//   scripts/plot_ankle.py out.csv docs/img   → PNG plots shown in docs/ankle.md
//
// CSV columns: pitch_deg, roll_deg, motor_a, motor_b [rad], closed-form minus generic motor angles
// (err_a, err_b) [rad], J11 J12 J21 J22 (θ̇_motor = J [ṗitch; ṙoll]), cond (σmax/σmin of J),
// tau_pitch_max, tau_roll_max [N m]: the largest pure pitch / roll torque the motors can produce
// within their torque limits (τ_serial = Jᵀ τ_motor), iterations of the generic SPIK.
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <spwbc/loops/loops.hpp>

int main(int argc, char** argv) {
  using namespace spwbc;
  using A = Ankle2RSS1UStandalone;
  const char* path = argc > 1 ? argv[1] : "ankle_workspace.csv";
  const Ankle2RSS1UGeometry geo;  // the reference biped's left ankle
  const auto model = A::makeModel(geo);
  auto loops = A::makeLoops(geo);
  static A::DataT data;
  LoopData<A::Loops> ld;
  initializeLoopModel(model, data, loops, ld, neutral(model));
  const Ankle2RSS1UClosedForm cf(geo);
  const Scalar tau_limit = model.effortLimit[A::v_motor[0]];
  constexpr Scalar deg = std::numbers::pi / 180;

  std::FILE* f = std::fopen(path, "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path);
    return 1;
  }
  std::fprintf(f, "pitch_deg,roll_deg,motor_a,motor_b,err_a,err_b,J11,J12,J21,J22,cond,tau_pitch_max,tau_roll_max,iterations\n");
  int points = 0, failures = 0, maxIt = 0;
  Scalar worstErr = 0, worstCond = 0, minTauPitch = 1e9, minTauRoll = 1e9;
  Vec<A::Tree::NQ> q = neutral(model);
  for (int ir = -50; ir <= 50; ++ir) {           // roll -25 … 25° in 0.5° steps
    for (int k = 0; k <= 160; ++k) {             // pitch serpentine -50 … 30° in 0.5° steps
      const int ip = (ir % 2 == 0) ? -100 + k : 60 - k;
      const Scalar pitch = 0.5 * ip * deg, roll = 0.5 * ir * deg;
      q[A::q_pitch] = pitch;
      q[A::q_roll] = roll;
      const LoopSolverResult r = solveInversePosition(model, data, loops, ld, q);
      Eigen::Vector2d th;
      Eigen::Matrix2d J;
      if (!r.ok() || !cf.motorAngles(pitch, roll, th) || !cf.jacobian(pitch, roll, th, J)) {
        ++failures;
        continue;
      }
      ++points;
      maxIt = std::max(maxIt, r.iterations);
      const Eigen::Vector2d err(th[0] - q[A::q_motor[0]], th[1] - q[A::q_motor[1]]);
      worstErr = std::max(worstErr, err.cwiseAbs().maxCoeff());
      const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
      const Scalar cond = sv[0] / sv[1];
      worstCond = std::max(worstCond, cond);
      // τ_motor = J⁻ᵀ τ_serial: the pure pitch (roll) torque t e_i needs |J⁻ᵀ e_i| t ≤ τ_limit.
      const Eigen::Matrix2d JinvT = J.transpose().inverse();
      const Scalar tp = tau_limit / JinvT.col(0).cwiseAbs().maxCoeff();
      const Scalar tr = tau_limit / JinvT.col(1).cwiseAbs().maxCoeff();
      minTauPitch = std::min(minTauPitch, tp);
      minTauRoll = std::min(minTauRoll, tr);
      std::fprintf(f, "%.2f,%.2f,%.9f,%.9f,%.3e,%.3e,%.9f,%.9f,%.9f,%.9f,%.6f,%.4f,%.4f,%d\n", pitch / deg, roll / deg,
                   q[A::q_motor[0]], q[A::q_motor[1]], err[0], err[1], J(0, 0), J(0, 1), J(1, 0), J(1, 1), cond, tp, tr,
                   r.iterations);
    }
  }
  std::fclose(f);

  std::printf("2RSS-1U ankle: crank %.3f m, rods %.3f / %.3f m, motor torque limit %.0f N m\n", geo.crank_length[0],
              geo.rod_length[0], geo.rod_length[1], tau_limit);
  std::printf("workspace pitch -50…30 deg, roll ±25 deg, 0.5 deg grid: %d points solved, %d failures\n", points, failures);
  std::printf("generic SPIK vs closed form: worst motor-angle difference %.2e rad, max %d Newton steps (warm)\n",
              worstErr, maxIt);
  std::printf("actuator Jacobian: worst condition number %.2f\n", worstCond);
  std::printf("torque map: min pure pitch torque %.1f N m, min pure roll torque %.1f N m over the workspace\n",
              minTauPitch, minTauRoll);
  std::printf("\n pitch  roll |  motor_a  motor_b [deg] | cond(J) | tau_pitch_max tau_roll_max [N m]\n");
  for (Scalar p : {-50.0, -25.0, 0.0, 15.0, 30.0})
    for (Scalar r : {-25.0, 0.0, 25.0}) {
      Eigen::Vector2d th;
      Eigen::Matrix2d J;
      if (!cf.motorAngles(p * deg, r * deg, th) || !cf.jacobian(p * deg, r * deg, th, J)) continue;
      const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
      const Eigen::Matrix2d JinvT = J.transpose().inverse();
      std::printf("%6.1f %5.1f | %8.2f %8.2f       | %7.3f | %13.1f %12.1f\n", p, r, th[0] / deg, th[1] / deg,
                  sv[0] / sv[1], tau_limit / JinvT.col(0).cwiseAbs().maxCoeff(),
                  tau_limit / JinvT.col(1).cwiseAbs().maxCoeff());
    }
  std::printf("\nwrote %s\n", path);
  return failures == 0 ? 0 : 2;
}
