// Forward motion as a state (simulate.hpp LongitudinalMode): the vehicle's
// speed v along the road, driven by the horizontal forces the road puts on
// it and slowed by the model's road load.
//
// The bodies' coordinates are relative to a frame that moves with the road
// speed v. A body with a fore-aft DOF moves relative to that frame, so the
// kinetic energy is T = ½·M_eff·v² + v·m_xᵀ·ż + ½·żᵀ·M·ż, with M_eff the
// total mass plus the rotating parts' equivalent mass and m_x = Nᵀ·M_full·e_x
// (how much mass each independent coordinate carries fore-aft). Lagrange's
// equations give
//     M·z̈ + m_x·v̇ = F             (the vibration model's own equations)
//     m_xᵀ·z̈ + M_eff·v̇ = F_road − F_aero − F_rolling − F_driveline
// with F_road the sum of every tyre's horizontal contact force on the
// ground (the footprint's and the enveloping road's tilted normal, and for a
// point tyre −N·slope: its normal on the road's slope, which is what makes
// the work the road input does on the vertical motion come out of the
// forward kinetic energy). Not the slip forces: their law takes the slip
// velocity relative to the moving frame, so they do no work on v. Solved
// by the Schur complement s = M_eff − m_xᵀ·M⁻¹·m_x, once per run:
// v̇ = (F_ext − m_xᵀ·M⁻¹·F)/s, z̈ = M⁻¹·F − (M⁻¹·m_x)·v̇. A model whose fore-aft DOFs carry most of its
// mass (s < M_eff/2: its body is free fore-aft) has its forward motion in
// those DOFs already and is refused.
//
// The state is the vibration model's [z, ż, internal, distance], then v − v0,
// then the works (J) of the drag, rolling resistance and driveline, the
// heat of the dampers, dry friction and tyres, the work of the drive and of
// the enveloping law's non-conservative slope (enveloping_power),
// integrated with the motion so that the energy split is as accurate as the
// integration; then, cruising, the controller's integral, or with a drive
// history its clock and positive work.
#pragma once

#include <Eigen/Core>

#include "roughride/model/model.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride::detail {

class ForwardMotion {
 public:
  // Works integrated as states, in this order after v.
  // `enveloping`: the work the vehicle does on the road through the
  // tandem-cam enveloping law's non-conservative slope (enveloping_power).
  enum Work { aero, rolling, driveline, dampers, friction, tires, drive, enveloping, works };

  // The cruise controller (LongitudinalMode::cruise): a drive force at the
  // wheels F = kp·(v_set − v) + ki·∫(v_set − v)dt, its integral a state
  // after the works, started at the resistance on the flat at v_set so that
  // a run on a smooth level road starts and stays in balance.
  struct Cruise {
    bool active = false;
    double set_speed = 0;  // m/s
    double kp = 0;         // N per m/s
    double ki = 0;         // N per m
  };

  // A drive history (LongitudinalMode::drive, simulate.hpp DriveHistory):
  // its clock is a state (rate 1) after the works, then the drive's
  // positive work (the traction that burns fuel).
  struct Drive {
    const DriveHistory* history = nullptr;  // null: no drive history
    double radius = 0;                      // m, torque → force (road_load.drive_radius)
    double stop_speed = 0.5;                // m/s, power → force at no less than this speed
  };

  // Throws InputError when the model's fore-aft DOFs carry most of its mass.
  // The speed state is the change from the initial speed v0, v − v0, so
  // that the solver's relative tolerance bears on what changes (a coastdown
  // loses a few % of its speed: a tolerance relative to v itself would leave
  // E_kg = (v0² − v²)/2 to the difference of two large, loose numbers).
  ForwardMotion(const Model& model, const RoadContact& contact, double wind, double initial_speed,
                Cruise cruise, Drive drive);

  int state_size() const { return speed_index_ + 1 + works + (cruise_.active ? 1 : 0) + (drive_.history ? 2 : 0); }
  int integral_index() const { return speed_index_ + 1 + works; }  // cruise
  int clock_index() const { return speed_index_ + 1 + works; }     // drive: t
  int traction_index() const { return speed_index_ + 2 + works; }  // drive: ∫max(F·v, 0) dt
  const Cruise& cruise() const { return cruise_; }
  // The drive force at state y (N, 0 in a coastdown).
  double drive_force(const double* y) const;
  // The distance (m) or time (s) from state y to the drive history's next
  // sample, where its slope changes (infinity: none ahead), and whether
  // that abscissa is a time.
  double next_drive_sample(const double* y) const;
  bool drive_by_time() const { return drive_.history && drive_.history->abscissa == DriveHistory::Abscissa::time; }
  // The integral state that makes the controller's force equal the
  // resistances on a level smooth road at its set speed under static loads.
  double balanced_integral(const Eigen::VectorXd& static_loads) const;
  int speed_index() const { return speed_index_; }
  double speed(const double* y) const { return initial_speed_ + y[speed_index_]; }
  int work_index(Work w) const { return speed_index_ + 1 + int(w); }
  double effective_mass() const { return effective_mass_; }

  // dy/dt at y; the workspace holds the forces and the corrected
  // accelerations afterwards (as compute_derivative's), and forward_acceleration v̇.
  void derivative(const double* y, Workspace& ws, double* dydt) const;

  // Kinetic energy of the vibration relative to the frame, with its
  // coupling to the forward motion: v·m_xᵀ·ż + ½·żᵀ·M·ż (J).
  double vibration_kinetic_energy(const double* y) const;

  // The resistances at speed v (N, ≥ 0 while moving forward): drag of the
  // air met at v + wind, rolling resistance of the tyres' current loads,
  // driveline losses.
  double aero_force(double v) const;
  double rolling_force(double v, const Eigen::VectorXd& tire_loads) const;
  double driveline_force(double v) const;
  // Σ of the tyres' horizontal forces on the vehicle (N, forward positive).
  double road_force(const Workspace& ws) const;
  // Power the vehicle loses to the road through the enveloping tyres'
  // contact law (W): the contact force is normal to the cams' plane of slope
  // tan β = (f − r)/l_s, but the height it acts on is the cams' mean
  // w = (f + r)/2, whose slope dw/ds differs from tan β on short waves. The
  // road's vertical push does N·(dw/ds)·v on the vibration, its horizontal
  // component −N·tan β does −N·tan β·(v + u) (u: the contact point's fore-aft
  // speed relative to the frame) on the vehicle: the difference
  // N·(tan β·(v + u) − dw/ds·v) is neither stored nor dissipated. Only
  // enveloping tyres: a point tyre's −N·slope is its height's own slope.
  double enveloping_power(const Workspace& ws) const;

 private:
  const Model& model_;
  const RoadContact& contact_;
  double wind_;
  double initial_speed_;
  Cruise cruise_;
  Drive drive_;
  int speed_index_;
  Eigen::VectorXd coupling_;       // m_x, kg per unit of each independent coordinate
  Eigen::VectorXd coupling_acc_;   // M⁻¹·m_x
  double effective_mass_ = 0;      // M_eff, kg
  double schur_ = 0;               // s, kg
};

}  // namespace roughride::detail
