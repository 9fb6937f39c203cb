// The built-in models against their published facts and against hand
// statics: every one compiles, its static tyre loads carry its weight, and
// its channel names are exactly the documented ones.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "roughride/model/builtin.hpp"
#include "roughride/model/model.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/model/statics.hpp"

using namespace roughride;

namespace {

double sum_loads(const Model& m) {
  double s = 0;
  for (Eigen::Index i = 0; i < m.static_state.tire_load.size(); ++i) s += m.static_state.tire_load[i];
  return s;
}

double tire_load(const Model& m, const std::string& tire) {
  const int i = m.find_tire(tire);
  EXPECT_GE(i, 0) << tire;
  return i < 0 ? 0.0 : m.static_state.tire_load[i];
}

std::vector<std::string> channel_names(const Model& m) {
  std::vector<std::string> names;
  for (const Channel& c : m.channels) names.push_back(c.name);
  return names;
}

}  // namespace

TEST(BuiltinModels, TheFiveOriginalModelsAreEmbedded) {
  for (const char* name : {"quarter-car", "golden-car", "truck-trailer-9dof", "tatra-815", "mini-baja"})
    EXPECT_NE(find_builtin_model(name), nullptr) << name;
}

TEST(BuiltinModels, EveryOneCompilesAndItsTyresCarryItsWeight) {
  ASSERT_GE(builtin_model_files().size(), 5u);
  for (const BuiltinModelFile& f : builtin_model_files()) {
    SCOPED_TRACE(f.name);
    Model m;
    ASSERT_NO_THROW(m = load_model(f.name));
    EXPECT_EQ(m.name, f.name);  // the file's `name` matches its file name
    EXPECT_FALSE(m.description.empty());
    const double weight = m.total_mass * m.gravity;
    EXPECT_NEAR(sum_loads(m), weight, 1e-9 * weight);
    for (Eigen::Index i = 0; i < m.static_state.tire_load.size(); ++i)
      EXPECT_GT(m.static_state.tire_load[i], 0.0) << m.tire_names[std::size_t(i)];
  }
}

TEST(BuiltinModels, DofCounts) {
  EXPECT_EQ(load_model("quarter-car").dof(), 2);
  EXPECT_EQ(load_model("golden-car").dof(), 2);
  EXPECT_EQ(load_model("truck-trailer-9dof").dof(), 9);
  // 9 mass DOFs; the paper's 6 massless contact coordinates are road inputs.
  EXPECT_EQ(load_model("tatra-815").dof(), 9);
  EXPECT_EQ(load_model("mini-baja").dof(), 7);
}

TEST(BuiltinModels, TruckChannelsAreExactlyTheSpecList) {
  const std::vector<std::string> expected = {
      "seat.az",          "susp1.travel",     "susp2.travel",     "susp3.travel",     "susp4.travel",
      "tire1.deflection", "tire2.deflection", "tire3.deflection", "tire4.deflection", "tire1.force",
      "tire2.force",      "tire3.force",      "tire4.force"};
  EXPECT_EQ(channel_names(load_model("truck-trailer-9dof")), expected);
}

TEST(BuiltinModels, TatraChannelsAreExactlyTheSpecList) {
  const std::vector<std::string> expected = {"cg.az",          "fa_right.az",    "ra_right.az",
                                             "tire_fr.force",  "tire_fl.force",  "tire_rfr.force",
                                             "tire_rrr.force", "tire_rfl.force", "tire_rrl.force"};
  const Model m = load_model("tatra-815");
  EXPECT_EQ(channel_names(m), expected);
  // The six contact forces are static + dynamic (total contact force), in N.
  for (const Channel& c : m.channels)
    if (c.name.find(".force") != std::string::npos) {
      EXPECT_EQ(c.quantity, ChannelQuantity::force) << c.name;
      EXPECT_EQ(c.source, ChannelSource::tire) << c.name;
      EXPECT_EQ(c.unit, "N") << c.name;
    }
}

TEST(BuiltinModels, MiniBajaChannelsAreExactlyTheSpecList) {
  const std::vector<std::string> expected = {"cg.az", "cg.ax", "front_wheel.az", "rear_wheel.az"};
  EXPECT_EQ(channel_names(load_model("mini-baja")), expected);
}

TEST(BuiltinModels, TatraMassAndHandStatics) {
  const Model m = load_model("tatra-815");
  EXPECT_NEAR(m.total_mass, 21500.0, 1e-9);
  const double g = m.gravity;
  // Hand statics: the sprung 17 000 kg sits 2.9 m behind the front axle and
  // 1.5 m ahead of the bogie centres, so the front axle takes 1.5/4.4 of it;
  // each bogie pivots at its centre and shares its load equally between its
  // two wheels; left and right are symmetric.
  const double front_wheel = (17000.0 * 1.5 / 4.4 + 2 * 600.0) * g / 2;
  const double rear_wheel = (17000.0 * 2.9 / 4.4 + 2 * 1650.0) * g / 4;
  for (const char* t : {"tire_fr", "tire_fl"}) EXPECT_NEAR(tire_load(m, t), front_wheel, 1e-9 * front_wheel) << t;
  for (const char* t : {"tire_rfr", "tire_rrr", "tire_rfl", "tire_rrl"})
    EXPECT_NEAR(tire_load(m, t), rear_wheel, 1e-9 * rear_wheel) << t;
}

TEST(BuiltinModels, TatraInputDelaysFollowTheWheelPositions) {
  const Model m = load_model("tatra-815");
  // Front axle 2.9 m ahead of the CG, bogie centre 1.5 m behind, wheels ±0.725 m.
  EXPECT_NEAR(m.tires[std::size_t(m.find_tire("tire_fr"))].offset, 0.0, 1e-12);
  EXPECT_NEAR(m.tires[std::size_t(m.find_tire("tire_rfr"))].offset, 2.9 + 1.5 - 0.725, 1e-12);
  EXPECT_NEAR(m.tires[std::size_t(m.find_tire("tire_rrl"))].offset, 2.9 + 1.5 + 0.725, 1e-12);
  EXPECT_EQ(m.tires[std::size_t(m.find_tire("tire_fl"))].track, TireTrack::left);
  EXPECT_EQ(m.tires[std::size_t(m.find_tire("tire_rrr"))].track, TireTrack::right);
}

TEST(BuiltinModels, MiniBajaMassAndFrontShare) {
  const Model m = load_model("mini-baja");
  EXPECT_NEAR(m.total_mass, 254.0, 1e-9);
  const double front = tire_load(m, "tire_fl") + tire_load(m, "tire_fr");
  EXPECT_NEAR(front / sum_loads(m), 0.43, 0.005);
}

TEST(BuiltinModels, MiniBajaRideFrequenciesAndDampingFromTheCompiledMatrices) {
  // The Mini Baja's representative set: 2.0 Hz front / 2.3 Hz rear ride
  // frequencies and a damping ratio of 0.3. The file defines them per corner
  // (its description and parameter comments): the static sprung load m_c on the wheel-rate
  // spring k_s in series with the tyre k_t, f = √(k_s·k_t/(k_s + k_t)/m_c)/2π,
  // and ζ = c_s/(2√(k_s·m_c)). Here every quantity is read from the compiled
  // model instead of the file's formulas: the wheel mass from the mass
  // matrix, k_s from the tangent stiffness coupling of the wheel to the body's
  // vertical coordinate (−K[wheel, body.z]), k_t from K[wheel, wheel] − k_s,
  // c_s from the damping matrix, and m_c from the static tyre load.
  const Model m = load_model("mini-baja");
  const LinearModel lin = linearize(m);
  const auto dof = [&](const std::string& name) {
    for (std::size_t i = 0; i < m.dof_names.size(); ++i)
      if (m.dof_names[i] == name) return Eigen::Index(i);
    ADD_FAILURE() << "no DOF " << name;
    return Eigen::Index(0);
  };
  const Eigen::Index bz = dof("body.z");
  const Eigen::MatrixXd k_static = tangent_stiffness(m, m.static_state.z);
  EXPECT_LT((k_static - lin.stiffness).norm(), 1e-9 * lin.stiffness.norm());  // linear springs: one tangent
  double sprung_sum = 0;
  for (const auto& [corner, f_target, kt_measured] :
       {std::make_tuple("fl", 2.0, 69000.0), std::make_tuple("fr", 2.0, 69000.0), std::make_tuple("rl", 2.3, 117000.0),
        std::make_tuple("rr", 2.3, 117000.0)}) {
    SCOPED_TRACE(corner);
    const Eigen::Index w = dof(std::string("wheel_") + corner + ".z");
    const double m_wheel = m.mass(w, w);
    EXPECT_NEAR(m_wheel, 18.5, 1e-12);
    const double ks = -lin.stiffness(w, bz);
    const double kt = lin.stiffness(w, w) - ks;
    const double cs = lin.damping(w, w);  // no tyre damping
    EXPECT_NEAR(-lin.damping(w, bz), cs, 1e-9 * cs);
    EXPECT_NEAR(kt, kt_measured, 1e-9 * kt_measured);
    const double m_c = tire_load(m, std::string("tire_") + corner) / m.gravity - m_wheel;
    sprung_sum += m_c;
    EXPECT_NEAR(std::sqrt(ks * kt / (ks + kt) / m_c) / (2 * M_PI), f_target, 1e-9);
    EXPECT_NEAR(cs / (2 * std::sqrt(ks * m_c)), 0.3, 1e-9);
  }
  // The four corner loads carry the sprung mass of the mass matrix (180 kg).
  EXPECT_NEAR(sprung_sum, m.mass(bz, bz), 1e-9 * sprung_sum);
  EXPECT_NEAR(m.mass(bz, bz), 180.0, 1e-9);
}

TEST(BuiltinModels, MiniBajaCgPointPitchKinematics) {
  // The cg point is the whole-vehicle CG, 0.518 m up; the sprung body rotates
  // about its own CG, which lies above and behind it. Nose-up pitch moves a
  // point below the rotation centre forward by (depth)·pitch.
  const Model m = load_model("mini-baja");
  const int ax = m.find_channel("cg.ax");
  ASSERT_GE(ax, 0);
  int pitch = -1;
  for (std::size_t i = 0; i < m.dof_names.size(); ++i)
    if (m.dof_names[i] == "body.pitch") pitch = int(i);
  ASSERT_GE(pitch, 0);
  const double h_sprung = (254.0 * 0.518 - 4 * 18.5 * 0.29) / 180.0;
  const Eigen::RowVectorXd row = m.kinematic_rows.row(m.channels[std::size_t(ax)].index);
  EXPECT_NEAR(row[pitch], h_sprung - 0.518, 1e-12);
  for (int i = 0; i < m.dof(); ++i) {
    if (i != pitch) {
      EXPECT_EQ(row[i], 0.0) << m.dof_names[std::size_t(i)];
    }
  }
}

TEST(BuiltinModels, TruckCargoParameters) {
  const Model empty = load_model("truck-trailer-9dof", {{"cargo_tractor", 0}, {"cargo_trailer", 0}});
  const Model half = load_model("truck-trailer-9dof");
  EXPECT_NEAR(half.total_mass - empty.total_mass, 12400.0, 1e-9);
}
