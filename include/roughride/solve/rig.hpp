// Rig inputs: the displacement histories of the actuators a
// vehicle stands on, one per tyre (and per body post), as a RoadProfile whose abscissa is time
// (x0: the first sample's time, dx: the sampling interval, both in s; each
// track in m, named after its tyre). simulate() drives them with
// SimulationOptions::rig.
#pragma once

#include <string>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/timeseries.hpp"

namespace roughride {

// A table with a `t` (or `time`) column in s, evenly spaced, and one column
// per tyre (m), and optionally one per driven ground point (a body post,
// below). InputError names the file, line and column.
RoadProfile rig_histories(const CsvTable& table);

// Either a CSV file (as above) or a generated input:
//   sine:f=HZ,amplitude=M[,duration=S][,phase=DEG][,tyres=A;B][,posts=P;Q]
//   sweep:f0=HZ,f1=HZ,amplitude=M,duration=S[,tyres=…][,posts=…]   (linear chirp)
//   step:height=M[,at=S][,duration=S][,tyres=…][,posts=…]
//   ramp:height=M,time=S[,duration=S][,tyres=…][,posts=…]          (the quasi-static load case)
// Tyres not listed stay at 0 (default: all, in phase; `tyres=` empty: none).
// Generated inputs are sampled at `rate` Hz (the histories are piecewise
// linear between samples).
//
// Body posts (a seven-post rig's displacement-controlled actuators): a
// point on `ground` that the model attaches elements to (the actuator's
// stiffness and damping, its load cell the element's force channel) is
// moved vertically by a column named after it, or by `posts=` (default:
// none; a post without a column stays at 0).
RoadProfile load_rig_inputs(const std::string& spec, const Model& model, double rate = 1000.0);

// Whether the histories move a ground point of the model (a column named
// after one): such a run is not one for exact stepping.
bool rig_drives_ground_points(const Model& model, const RoadProfile& histories);

}  // namespace roughride
