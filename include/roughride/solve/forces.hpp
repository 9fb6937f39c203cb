// Force evaluation over a compiled Model — the engine's inner loop (MuJoCo's
// engine_passive). Plain functions over immutable Model data and a mutable
// Workspace; no allocation and no virtual dispatch per call.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <vector>

#include "roughride/model/element_law.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/tire/enveloping.hpp"
#include "roughride/tire/footprint.hpp"

namespace roughride {

// Per-run mutable state (MuJoCo's mjData): scratch vectors sized once.
struct Workspace {
  explicit Workspace(const Model& model);

  Eigen::VectorXd element_deflection, element_rate, element_force;  // per element
  Eigen::VectorXd element_state;                                    // per element: its internal state (0 if none)
  Eigen::VectorXd element_base, element_base_rate;                  // per element: what a rig's driven ground
                                                                    // points add to its deflection and rate
                                                                    // (m, m/s; 0 elsewhere)
  Eigen::VectorXd tire_deflection, tire_rate, tire_load;            // per tyre; load ≥ 0 (vertical, N)
  Eigen::VectorXd tire_longitudinal_force, tire_lateral_force;      // per tyre, N, on the wheel at its contact
                                                                    // point (+x forward, +y left)
  Eigen::VectorXd tire_longitudinal_velocity, tire_lateral_velocity;  // per tyre, m/s, of the contact point
  Eigen::VectorXd tire_longitudinal_state, tire_lateral_state;      // per tyre, N: slip-force states (0 if none)
  Eigen::VectorXd tire_spring_force, tire_energy;                   // per tyre: springs' force along the contact
                                                                    // normal (N) and their stored energy (J)
  double speed = 0;                                                 // m/s, of the latest evaluation
  double forward_acceleration = 0;                                  // m/s², v̇ of a run whose speed is a state (else 0)
  double drive_power = 0;                                           // W, the drive's power at the wheels (cruise; else 0)
  Eigen::VectorXd road_elevation, road_rate;                        // per tyre, m (relative to the run's
                                                                    // reference elevation) and m/s
  Eigen::VectorXd road_slope;                                       // per tyre, m/m
  Eigen::VectorXd contact_slope;                                    // per tyre: tan of the contact plane's
                                                                    // forward slope (enveloping: tan β)
  Eigen::VectorXd state;                                            // y at the latest output sample (the
                                                                    // recorder sets it; not per step)
  Eigen::VectorXd generalized_force;                                // N
  // The run's applied forces and moments (solve/excitation.hpp) as a
  // generalised force (N, N·m), set by the solver at each evaluation's time
  // and added by compute_derivative while `external_active`.
  Eigen::VectorXd external_force;
  bool external_active = false;
  // The force kernel's stacked buffers (model/force_kernel.hpp).
  Eigen::Matrix<double, Eigen::Dynamic, 2> motion;                  // [deflection, rate] per element, then tyre
  Eigen::VectorXd stacked_force;                                    // [F; N] (and [Fx; Fy]: ForceKernel)
  // Which slope a tyre exactly on a road knot reads: +1 the interval after
  // it, −1 the one before (the end stages of a solver step landing on it).
  int knot_side = +1;
  Eigen::VectorXd acceleration;                                     // z'', m/s²
  // Tangents (compute_jacobian only): per element ∂F/∂d, ∂F/∂v; per tyre
  // ∂N/∂h, ∂N/∂h'; and the assembled n × n stiffness and damping.
  Eigen::VectorXd element_stiffness, element_damping, tire_stiffness, tire_damping;
  // ∂f_x/∂w, ∂f_x/∂w' of the contact law (footprint, enveloping), and
  // ∂f_z/∂s, ∂f_x/∂s along the road (the travelled distance's column).
  Eigen::VectorXd tire_fx_stiffness, tire_fx_damping, tire_fz_distance, tire_fx_distance;
  Eigen::MatrixXd stiffness, damping;
};

// How a run meets its road: which track each tyre reads, and the speed.
//
// Elevations are taken relative to a reference (the road under the front tyre
// at the start), so a levelling file at 5 000 m above sea level gives the same
// response as one at 0 m: the engine's coordinates stay small displacements
// and keep their full precision.
struct RoadContact {
  const RoadProfile* road = nullptr;  // nullptr: flat road at zero elevation
  // A rig (make_rig_contact): each tyre stands on an actuator, and its line
  // is the actuator's displacement history over time (road->dx: the
  // sampling interval, s). The vehicle does not travel: the run's distance
  // state is then its clock (ds/dt = 1) and tyres read their line at s, not
  // s − offset.
  bool rig = false;
  // Per tyre: the elevations it reads (m, every road->dx): one of the road's
  // tracks, or for a `surface` tyre the line at its lateral position
  // (surface_line), owned here and shared by the copies of this contact.
  std::vector<const std::vector<double>*> tire_line;
  std::shared_ptr<const std::vector<std::vector<double>>> surface_lines;
  double reference_elevation = 0;     // m, subtracted from every sampled elevation
  // Per tyre: the track's samples as footprint tyres read them (all of the
  // terrain under the wheel, not one point), or an empty view on a flat road.
  std::vector<TrackView> tire_view;
  // Enveloping tyres: the tandem-cam effective road of their track and cams,
  // computed once per run (tyres that share both share one), and each tyre's
  // index into it (−1: not enveloping, or a flat road).
  std::vector<EffectiveRoad> effective_roads;
  std::vector<int> tire_effective;
  // A rig's driven ground points (Model::ground_ends): per element end on
  // one, its history (m over the rig's clock); the element's deflection
  // gains coefficient·u(t) and its rate coefficient·u̇(t).
  struct ElementBase {
    int element = -1;
    double coefficient = 0;
    const std::vector<double>* line = nullptr;
  };
  std::vector<ElementBase> element_bases;
};

// Resolves each tyre's line on this road (left/right on two-track roads; the
// only track otherwise; tyres with no track read the first; `surface` tyres,
// and left/right tyres on a road whose tracks have other names, the surface
// at their own lateral position, from road->track_offsets) and the reference
// elevation (the first track's elevation at the profile start).
RoadContact make_road_contact(const Model& model, const RoadProfile* road);
// A rig's contact: `histories` holds one track per tyre, named after it
// (point tyres only), and optionally one per driven ground point (a body
// post: its elements' ends follow it; ground points without a column stay
// put), its abscissa time. InputError names the file and the tyre or
// column that does not match.
RoadContact make_rig_contact(const Model& model, const RoadProfile& histories);

// Evaluates every element and tyre at state y = [z, z', internal, distance]
// for travel speed `speed` (m/s), and writes dy/dt. Fills the workspace
// (forces, deflections, road input) as a by-product for the channels.
void compute_derivative(const Model& model, const RoadContact& contact, double speed, const double* y,
                        Workspace& ws, double* dydt);

// The Jacobian ∂(dy/dt)/∂y at state y (state_size² entries, column-major, as
// SUNDIALS' dense matrices), from the laws' analytic tangents. Fills the
// workspace as compute_derivative does. The road is piecewise linear, so its
// slope's change across a knot is not part of the tangent.
void compute_jacobian(const Model& model, const RoadContact& contact, double speed, const double* y, Workspace& ws,
                      double* jacobian);

// Power turned into heat (W) by every element and tyre at the state last
// evaluated into `ws` (element_dissipation, point_tire_dissipation).
double dissipated_power(const Model& model, const Workspace& ws);
// The same by where the heat goes (W): dampers (every element law but dry
// friction: dampers, series dampers, bump stops), dry friction, and tyres
// (contact damping, slip relaxation, the rigid ring's sidewalls).
struct DissipationSplit {
  double dampers = 0, friction = 0, tires = 0;
};
DissipationSplit dissipated_power_split(const Model& model, const Workspace& ws);
// Energy stored in every element's and tyre's springs (J) at that state.
double stored_energy(const Model& model, const Workspace& ws);
// Kinetic + stored + gravitational energy (J) at state y (z' = y[n..2n)),
// with ws evaluated at y; gravity's potential is −Q_gravityᵀ·z.
double mechanical_energy(const Model& model, const Workspace& ws, const double* y);

// The road elevation (relative to the contact's reference) and its rate under
// each tyre at travelled distance `distance`, into the workspace; on a rig
// also what its driven ground points add to their elements (element_base).
void sample_road(const Model& model, const RoadContact& contact, double speed, double distance, Workspace& ws);

}  // namespace roughride
