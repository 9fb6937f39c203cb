// The force kernel (model/force_kernel.hpp: sparse motion rows, force rows
// and M⁻¹) against the dense equations of motion written out here from the
// model's own rows and mass matrix: the generalized force
// Q = Q_gravity − Eᵀ·F + Tᵀ·N + TXᵀ·Fx + TYᵀ·Fy and z̈ solved from M·z̈ = Q,
// for a built-in model of every tyre kind; and no heap allocation in a
// derivative evaluation (the engine's inner loop).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <random>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/forces.hpp"

// Heap allocations on this thread: malloc is interposed in the test binary
// and counts its calls before handing them to glibc's own (operator new and
// Eigen's aligned temporaries both come through it). Counting only, nothing
// else changes. Not under AddressSanitizer, which owns malloc itself.
#if !defined(__SANITIZE_ADDRESS__)
#define ROUGHRIDE_COUNT_ALLOCATIONS 1
namespace {
thread_local std::size_t allocations = 0;
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  ++allocations;
  return __libc_malloc(size);
}
#endif

namespace roughride {
namespace {

struct Case {
  const char* model;
  const char* tyres;  // what the case covers
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.model << " (" << c.tyres << ")"; }

class ForceKernel : public testing::TestWithParam<Case> {};

TEST_P(ForceKernel, EqualsTheDenseEquationsOfMotionAndAllocatesNothing) {
  const Model model = load_model(GetParam().model);
  RoadLoadOptions o;
  o.length = 120;
  o.tracks = 2;
  o.coherence = "parametric:class=C";
  const RoadProfile road = load_road("iso8608:C", o);
  const RoadContact contact = make_road_contact(model, &road);
  const int n = model.dof(), ns = model.state_size();
  // The static state moved a little (a few mm and cm/s: tyres stay in
  // contact, the laws off their rest point), 40 m along the road.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(ns);
  y.head(n) = model.static_state.z;
  for (int i = 0; i < n; ++i) y[i] += 0.003 * normal(rng), y[n + i] = 0.05 * normal(rng);
  y[ns - 1] = 40.0;
  Workspace ws(model);
  Eigen::VectorXd dydt(ns);
  const double speed = 60 / 3.6;
  compute_derivative(model, contact, speed, y.data(), ws, dydt.data());

  const Eigen::Map<const Eigen::VectorXd> z(y.data(), n), zd(y.data() + n, n);
  Eigen::VectorXd q = model.gravity_force - model.element_rows.transpose() * ws.element_force +
                      model.tire_rows.transpose() * ws.tire_load;
  if (model.tires_horizontal)
    q += model.tire_longitudinal_rows.transpose() * ws.tire_longitudinal_force +
         model.tire_lateral_rows.transpose() * ws.tire_lateral_force;
  const Eigen::VectorXd acceleration = model.mass.ldlt().solve(q);
  const double scale = acceleration.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.1);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(dydt[n + i], acceleration[i], 1e-9 * scale) << model.dof_names[std::size_t(i)];
  EXPECT_LT((ws.generalized_force - q).cwiseAbs().maxCoeff(), 1e-9 * q.cwiseAbs().maxCoeff());
  // The rows the laws read: element deflections and rates, contact velocities.
  // (The skidder has no elements: its tyres carry it.)
  const Eigen::VectorXd d = model.element_rows * z, v = model.element_rows * zd;
  ASSERT_EQ(ws.element_deflection.size(), d.size());
  if (d.size() > 0) {
    EXPECT_LT((ws.element_deflection - d).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((ws.element_rate - v).cwiseAbs().maxCoeff(), 1e-12);
  }
  if (model.tires_horizontal) {
    EXPECT_LT((ws.tire_longitudinal_velocity - model.tire_longitudinal_rows * zd).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((ws.tire_lateral_velocity - model.tire_lateral_rows * zd).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_GT(ws.tire_load.minCoeff(), 0.0) << "a tyre left the road: the case would not test its contact";

#ifdef ROUGHRIDE_COUNT_ALLOCATIONS
  const std::size_t before = allocations;
  for (int k = 0; k < 10; ++k) compute_derivative(model, contact, speed, y.data(), ws, dydt.data());
  EXPECT_EQ(allocations - before, 0u) << "a derivative evaluation allocated";
  const std::size_t probe = allocations;
  std::vector<double> counted(100);  // the counter itself sees allocations
  EXPECT_GT(allocations, probe);
#endif
}

INSTANTIATE_TEST_SUITE_P(
    BuiltIn, ForceKernel,
    testing::Values(Case{"truck-trailer-9dof", "point tyres, vertical forces only"},
                    Case{"tractor-semitrailer", "rigid rings on the tandem-cam road, surface lines"},
                    Case{"skidder", "footprint tyres with slip, no elements"},
                    Case{"tatra-815", "stick-slip friction's internal states"}),
    [](const testing::TestParamInfo<Case>& info) {
      std::string name = info.param.model;
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

}  // namespace
}  // namespace roughride
