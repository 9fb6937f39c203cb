// Rig inputs (issue 13 §1): the displacement histories of the actuators a
// vehicle stands on, one per tyre, as a RoadProfile whose abscissa is time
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
// per tyre (m). InputError names the file, line and column.
RoadProfile rig_histories(const CsvTable& table);

// Either a CSV file (as above) or a generated input:
//   sine:f=HZ,amplitude=M[,duration=S][,phase=DEG][,tyres=A;B]
//   sweep:f0=HZ,f1=HZ,amplitude=M,duration=S[,tyres=…]   (linear chirp)
//   step:height=M[,at=S][,duration=S][,tyres=…]
//   ramp:height=M,time=S[,duration=S][,tyres=…]          (the quasi-static load case)
// Tyres not listed stay at 0 (default: all, in phase). Generated inputs are
// sampled at `rate` Hz (the histories are piecewise linear between samples).
RoadProfile load_rig_inputs(const std::string& spec, const Model& model, double rate = 1000.0);

}  // namespace roughride
