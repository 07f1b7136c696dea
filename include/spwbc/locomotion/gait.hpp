#pragma once
/// @file gait.hpp
/// Gait schedule of a biped (docs/locomotion.md, eqs. L1-L4): gait types with their DS/LS/RS/NS
/// durations, gait selection from the commanded speed with hysteresis, and a per-tick scheduler
/// that turns the gait into the contact phase of the controller (wbc/contact_phase.hpp), the swing
/// phase s in [0, 1] of each foot and its time to touchdown.
///
/// Timeline of one gait (period T, per-foot stance duration T_st), cycle time t in [0, T):
///   left  foot in stance for (t mod T)        < T_st,           (L1)
///   right foot in stance for ((t - T/2) mod T) < T_st.
/// T_st > T/2 gives two DS phases of T_st - T/2 (walking), T_st < T/2 two NS phases of
/// T/2 - T_st (running). The cycle starts at a left touchdown, which is also the only instant
/// where the gait may change (except from Stand, which switches at once).
///
/// Contact switches are scheduled, and a touchdown is also checked against a measured contact flag:
/// a swing foot that touches down after at least `early_touchdown_phase` of its swing starts its
/// stance at once; one that has not touched down at the planned time stays in (extended) swing
/// for at most `max_swing_extension` seconds and is then declared in contact. Neither case is an
/// error: every tick yields a valid phase.
#include "spwbc/config.hpp"
#include "spwbc/wbc/contact_phase.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace spwbc::locomotion {

using wbc::ContactPhase;

enum class GaitType : std::uint8_t { Stand, Walk, FastWalk, Run };

constexpr const char* to_string(GaitType g) {
  switch (g) {
    case GaitType::Stand: return "Stand";
    case GaitType::Walk: return "Walk";
    case GaitType::FastWalk: return "FastWalk";
    case GaitType::Run: return "Run";
  }
  return "?";
}

/// Timing of one periodic gait (L1): cycle period T and per-foot stance duration T_st.
struct GaitTiming {
  Scalar period = 0.8;
  Scalar stance = 0.5;
  /// Duration of each of the two DS phases of a cycle (0 for a run).
  Scalar doubleSupport() const { return stance > 0.5 * period ? stance - 0.5 * period : 0.0; }
  /// Duration of each single-support (LS or RS) phase.
  Scalar singleSupport() const { return 0.5 * period - doubleSupport() - flight(); }
  /// Duration of each of the two NS (flight) phases of a cycle (0 for a walk).
  Scalar flight() const { return stance < 0.5 * period ? 0.5 * period - stance : 0.0; }
  Scalar swing() const { return period - stance; }
};

/// Gait table (docs/locomotion.md, Table L1) and the speed thresholds of the automatic selection.
struct GaitSettings {
  GaitTiming walk{0.8, 0.5};        ///< DS 0.10, LS/RS 0.30 s
  GaitTiming fast_walk{0.6, 0.36};  ///< DS 0.06, LS/RS 0.24 s
  GaitTiming run{0.6, 0.22};        ///< LS/RS 0.22, NS 0.08 s
  Scalar v_fast_walk = 0.6;         ///< walk -> fast walk above this speed [m/s]
  Scalar v_run = 1.1;               ///< fast walk -> run above this speed [m/s]
  Scalar hysteresis = 0.1;          ///< switch back down only below threshold - hysteresis
  Scalar v_stand = 0.02;            ///< Stand when |v| and |yaw rate| (rad/s) are below this
  Scalar min_swing = 0.15;          ///< shortest planned swing [s] (after a gait change)
  Scalar early_touchdown_phase = 0.6;  ///< a measured contact ends the swing once s >= this
  Scalar max_swing_extension = 0.08;   ///< late touchdown: swing extended at most this long [s]
  /// Gait start from Stand: both feet stay in stance this long before the gait's timeline (L1)
  /// begins, so that the CoM can move over the first stance foot before the first lift-off [s].
  Scalar start_double_support = 0.3;

  GaitTiming timing(GaitType g) const {
    switch (g) {
      case GaitType::Walk: return walk;
      case GaitType::FastWalk: return fast_walk;
      case GaitType::Run: return run;
      case GaitType::Stand: break;
    }
    return GaitTiming{walk.period, std::numeric_limits<Scalar>::infinity()};
  }
};

/// Automatic gait selection from the commanded planar speed |v_cmd| and yaw rate (L2), with
/// hysteresis so that a speed near a threshold does not chatter between two gaits.
inline GaitType selectGait(Scalar speed, Scalar yaw_rate, GaitType current, const GaitSettings& s) {
  if (!(std::isfinite(speed) && std::isfinite(yaw_rate))) return GaitType::Stand;
  speed = std::abs(speed);
  if (speed < s.v_stand && std::abs(yaw_rate) < s.v_stand) return GaitType::Stand;
  const Scalar up_fw = s.v_fast_walk, up_run = s.v_run;
  const Scalar dn_fw = s.v_fast_walk - s.hysteresis, dn_run = s.v_run - s.hysteresis;
  switch (current) {
    case GaitType::Run:
      return speed >= dn_run ? GaitType::Run : (speed >= dn_fw ? GaitType::FastWalk : GaitType::Walk);
    case GaitType::FastWalk:
      return speed >= up_run ? GaitType::Run : (speed >= dn_fw ? GaitType::FastWalk : GaitType::Walk);
    case GaitType::Walk:
    case GaitType::Stand: break;
  }
  return speed >= up_run ? GaitType::Run : (speed >= up_fw ? GaitType::FastWalk : GaitType::Walk);
}

/// How the last touchdown of a foot happened.
enum class TouchdownKind : std::uint8_t {
  None,      ///< no touchdown yet
  Nominal,   ///< at the planned time (with contact measured, or without a measurement)
  Early,     ///< measured contact before the planned time: stance started early
  Late,      ///< measured contact after the planned time, within the extension bound
  Forced,    ///< no contact measured within the extension bound: contact declared anyway
};

constexpr const char* to_string(TouchdownKind k) {
  switch (k) {
    case TouchdownKind::None: return "None";
    case TouchdownKind::Nominal: return "Nominal";
    case TouchdownKind::Early: return "Early";
    case TouchdownKind::Late: return "Late";
    case TouchdownKind::Forced: return "Forced";
  }
  return "?";
}

/// State of one foot in the scheduler.
struct FootSchedule {
  bool contact = true;
  Scalar elapsed = 0.0;   ///< time since the current stance/swing began [s]
  Scalar duration = std::numeric_limits<Scalar>::infinity();  ///< planned duration of it [s]
  TouchdownKind last_touchdown = TouchdownKind::None;
};

/// Per-tick gait scheduler (L1-L4). Plain data, no heap; `update` is called once per control tick.
class GaitSchedule {
 public:
  GaitSettings settings;

  /// Both feet in stance, gait Stand (or `g`, started at a left touchdown).
  void reset(GaitType g = GaitType::Stand) {
    gait_ = GaitType::Stand;
    t_ = 0.0;
    for (auto& f : foot_) f = FootSchedule{};
    if (g != GaitType::Stand) startGait(g, false);
  }

  /// Advances the schedule by dt. `requested` is the commanded gait (taken at the next cycle
  /// boundary, at once from Stand). `measured_contact` (may be null: no measurement) holds the
  /// measured contact flag of each foot. Returns the contact phase of this tick.
  ContactPhase update(Scalar dt, GaitType requested, const bool* measured_contact = nullptr) {
    if (!(dt > 0.0) || !std::isfinite(dt)) dt = 0.0;  // bad dt: the schedule holds still
    requested_ = requested;
    if (gait_ == GaitType::Stand && requested != GaitType::Stand && foot_[0].contact && foot_[1].contact) {
      startGait(requested, true);
    }
    t_ += dt;
    for (auto& f : foot_) f.elapsed += dt;
    for (int side = 0; side < 2; ++side) {
      FootSchedule& f = foot_[std::size_t(side)];
      if (!f.contact) {
        const bool meas = measured_contact != nullptr && measured_contact[side];
        const bool have_meas = measured_contact != nullptr;
        const Scalar s = f.elapsed / f.duration;
        TouchdownKind kind = TouchdownKind::None;
        if (f.elapsed < f.duration) {
          if (meas && s >= settings.early_touchdown_phase) kind = TouchdownKind::Early;
        } else if (!have_meas) {
          kind = TouchdownKind::Nominal;
        } else if (meas) {
          kind = f.elapsed - f.duration < dt ? TouchdownKind::Nominal : TouchdownKind::Late;
        } else if (f.elapsed >= f.duration + settings.max_swing_extension) {
          kind = TouchdownKind::Forced;
        }
        if (kind != TouchdownKind::None) touchdown(side, kind);
      } else if (f.elapsed >= f.duration) {
        liftoff(side);
      }
    }
    return phase();
  }

  ContactPhase phase() const {
    const bool l = foot_[0].contact, r = foot_[1].contact;
    return l && r ? ContactPhase::DS : (l ? ContactPhase::LS : (r ? ContactPhase::RS : ContactPhase::NS));
  }
  GaitType gait() const { return gait_; }
  GaitType requested() const { return requested_; }
  GaitTiming timing() const { return settings.timing(gait_); }
  /// Time since the last cycle boundary (left touchdown) [s]; negative during the start double
  /// support of a gait started from Stand (the timeline begins at 0).
  Scalar cycleTime() const { return t_; }
  const FootSchedule& foot(int side) const { return foot_[std::size_t(side)]; }
  bool inContact(int side) const { return foot_[std::size_t(side)].contact; }

  /// Swing phase s in [0, 1] of foot `side` (0 in stance; 1 while a late swing is extended).
  Scalar swingPhase(int side) const {
    const FootSchedule& f = foot_[std::size_t(side)];
    if (f.contact) return 0.0;
    const Scalar s = f.elapsed / f.duration;
    return s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  }
  /// Time left in the current stance or swing phase (0 when overdue) [s]; +inf in a Stand stance.
  Scalar timeLeft(int side) const {
    const FootSchedule& f = foot_[std::size_t(side)];
    const Scalar r = f.duration - f.elapsed;
    return r > 0.0 ? r : 0.0;
  }
  /// Time to the next touchdown of foot `side` [s] (swing: planned touchdown; stance: lift-off plus
  /// the swing of the current timeline; +inf in Stand).
  Scalar timeToTouchdown(int side) const {
    const FootSchedule& f = foot_[std::size_t(side)];
    if (!f.contact) return timeLeft(side);
    const Scalar lift = timeLeft(side);
    if (!std::isfinite(lift)) return lift;
    return lift + swingDuration(side, t_ + lift);
  }

  /// Predicted contact of foot `side` at time tau >= 0 from now (L4): the current phase until its
  /// planned end, the next phase as the scheduler will plan it (L3), then the timeline (L1) of the
  /// current gait. A gait change requested for the next cycle is not anticipated.
  bool predictContact(int side, Scalar tau) const {
    Scalar td = 0.0;
    return predict(side, tau, td);
  }
  /// Time from now (>= 0) of the touchdown that starts the stance foot `side` is predicted to be
  /// in at time tau (0 for the current stance); for a predicted swing, its coming touchdown. This
  /// is the touchdown time the footstep planner needs.
  Scalar predictTouchdownTime(int side, Scalar tau) const {
    Scalar td = 0.0;
    predict(side, tau, td);
    return td;
  }

 private:
  static Scalar wrap(Scalar t, Scalar T) {
    Scalar r = std::fmod(t, T);
    return r < 0.0 ? r + T : r;
  }
  static Scalar offset(int side, const GaitTiming& g) { return side == 0 ? 0.0 : 0.5 * g.period; }
  /// Time to the scheduled lift-off of foot `side` at cycle time t (0 if it should be swinging).
  Scalar scheduledLiftoff(int side, Scalar t) const {
    if (gait_ == GaitType::Stand) return std::numeric_limits<Scalar>::infinity();
    if (t < 0.0) return -t + scheduledLiftoff(side, 0.0);  // start double support
    const GaitTiming g = timing();
    const Scalar local = wrap(t - offset(side, g), g.period);
    return local < g.stance ? g.stance - local : 0.0;
  }
  /// Planned stance duration of a foot touching down at cycle time t: to its scheduled lift-off,
  /// or through the next scheduled stance when it lands during its scheduled swing (early).
  Scalar stanceDuration(int side, Scalar t) const {
    if (gait_ == GaitType::Stand) return std::numeric_limits<Scalar>::infinity();
    const GaitTiming g = timing();
    const Scalar local = wrap(t - offset(side, g), g.period);
    return local < g.stance ? g.stance - local : g.period - local + g.stance;
  }
  bool predict(int side, Scalar tau, Scalar& td) const {
    const FootSchedule& f = foot_[std::size_t(side)];
    const Scalar rem = timeLeft(side);
    if (tau < rem) {
      td = f.contact ? 0.0 : rem;
      return f.contact;
    }
    if (!f.contact) {
      td = rem;
      if (tau < rem + stanceDuration(side, t_ + rem)) return true;
    } else {
      const Scalar sw_end = rem + swingDuration(side, t_ + rem);
      td = sw_end;
      if (tau < sw_end) return false;
      if (tau < sw_end + stanceDuration(side, t_ + sw_end)) return true;
    }
    const GaitTiming g = timing();  // beyond the next phase: the timeline (L1)
    if (t_ + tau < 0.0) {  // still in the start double support
      td = 0.0;
      return true;
    }
    const Scalar local = wrap(t_ + tau - offset(side, g), g.period);
    const bool stance = local < g.stance;
    td = stance ? tau - local : tau - local + g.period;
    if (td < 0.0) td = 0.0;
    return stance;
  }
  /// Planned swing duration of a foot lifting off at cycle time t: to its next scheduled
  /// touchdown, at least min_swing (L3).
  Scalar swingDuration(int side, Scalar t) const {
    const GaitTiming g = timing();
    const Scalar local = wrap(t - offset(side, g), g.period);
    const Scalar d = g.period - local;
    return d > settings.min_swing ? d : settings.min_swing;
  }
  /// From Stand (`from_stand`) the timeline starts after the start double support; reset(g)
  /// starts it at once.
  void startGait(GaitType g, bool from_stand) {
    gait_ = g;
    t_ = from_stand && settings.start_double_support > 0.0 ? -settings.start_double_support : 0.0;
    replanStances();
  }
  /// Stance feet take their lift-off from the (new) timeline; swing feet keep their touchdown.
  void replanStances() {
    for (int side = 0; side < 2; ++side) {
      FootSchedule& f = foot_[std::size_t(side)];
      if (f.contact) f.duration = f.elapsed + scheduledLiftoff(side, t_);
    }
  }
  void touchdown(int side, TouchdownKind kind) {
    FootSchedule& f = foot_[std::size_t(side)];
    f.contact = true;
    f.elapsed = 0.0;
    f.last_touchdown = kind;
    if (side == 0) {  // cycle boundary: the requested gait starts here
      gait_ = requested_;
      t_ = 0.0;
      replanStances();
    } else {
      f.duration = stanceDuration(side, t_);
    }
  }
  void liftoff(int side) {
    FootSchedule& f = foot_[std::size_t(side)];
    f.contact = false;
    f.elapsed = 0.0;
    f.duration = swingDuration(side, t_);
  }

  GaitType gait_ = GaitType::Stand, requested_ = GaitType::Stand;
  Scalar t_ = 0.0;
  std::array<FootSchedule, 2> foot_{};
};

}  // namespace spwbc::locomotion
