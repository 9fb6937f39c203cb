// Many vehicles, one road: two different vehicles' estimates of the same
// road (closed loop), aligned and merged.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "road_inference_util.hpp"
#include "roughride/error.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/study/road_merge.hpp"

namespace roughride {
namespace {

using testing_util::drive;

struct TwoVehicles {
  testing_util::Drive car, truck;
  RoadInferenceResult car_estimate, truck_estimate;
};

const TwoVehicles& two_vehicles() {
  static const TwoVehicles v = [] {
    TwoVehicles t;
    // One road (seed 41), a car at 72 km/h with a phone on the body and a
    // truck with trailer at 60 km/h with a travel sensor on two axles.
    const Model car = load_model("quarter-car");
    const Model truck = load_model("truck-trailer-9dof", {{"c_tire", 0.0}});
    t.car = drive(car, "iso8608:C", 600, 72, {"body.az"}, 100, 0.03, 0.2, 41);
    t.truck = drive(truck, "iso8608:C", 600, 60, {"susp1.travel", "susp3.travel"}, 100, 0.0005, 0.0, 41);
    RoadInferenceOptions oc;
    oc.noise = {{"body.az", 0.03}};
    oc.draws = 16;
    t.car_estimate = infer_road(car, t.car.record, oc);
    RoadInferenceOptions ot;
    ot.noise = {{"susp1.travel", 0.0005}, {"susp3.travel", 0.0005}};
    ot.draws = 16;
    t.truck_estimate = infer_road(truck, t.truck.record, ot);
    return t;
  }();
  return v;
}

TEST(RoadMerge, TwoVehiclesAgreeAndTheMergeIsTighter) {
  const TwoVehicles& v = two_vehicles();
  const RoadEstimate a = road_estimate_of(v.car_estimate), b = road_estimate_of(v.truck_estimate);
  RoadMergeOptions o;
  const RoadMergeResult r = merge_road_estimates({a, b}, o);
  ASSERT_EQ(r.tracks.size(), 1u);
  const RoadMergeTrack& t = r.tracks[0];
  std::cerr << "car and truck: segment IRIs within " << 100 * t.spread << " % of the merged (mean "
            << 100 * t.mean_spread << " %)\n";
  // The published target: several vehicles on one road agree within 5 %;
  // each of these two is within 3 % of the truth per 100 m in the
  // closed-loop tests, so their mean departure from the merge is below 5 %.
  EXPECT_LT(t.mean_spread, 0.05);
  // Inverse-variance weighting: the merged σ at least as tight as either.
  for (std::size_t k = 0; k < r.merged.samples(); k += 97) {
    const double x = r.merged.x0 + double(k) * r.merged.dx;
    const double sa = a.sd[0][std::size_t(std::lround((x - a.x0) / a.dx))];
    EXPECT_LE(r.merged.sd[0][k], sa * (1 + 1e-9) + 1e-12) << x;
  }
  // The merged IRI against the truth's: no worse than the worse input.
  std::vector<double> truth(r.merged.samples());
  for (std::size_t k = 0; k < truth.size(); ++k)
    truth[k] = sample_track(v.car.road, 0, r.merged.x0 + double(k) * r.merged.dx).elevation;
  const double true_iri = iri(truth, r.merged.dx);
  const double worst = std::max(std::abs(v.car_estimate.iri[0].of_profile - true_iri),
                                std::abs(v.truck_estimate.iri[0].of_profile - true_iri));
  EXPECT_LE(std::abs(t.iri - true_iri), worst + 0.01 * true_iri);
}

TEST(RoadMerge, CorrelationFindsAShiftedRecord) {
  const TwoVehicles& v = two_vehicles();
  RoadEstimate a = road_estimate_of(v.car_estimate), b = road_estimate_of(v.truck_estimate);
  b.x0 += 7.3;  // the truck's positions 7.3 m off (a GPS offset)
  RoadMergeOptions o;
  o.align = MergeAlignment::correlation;
  const RoadMergeResult r = merge_road_estimates({a, b}, o);
  std::cerr << "shift found " << r.shifts[1] << " m, correlation " << r.correlations[1] << "\n";
  // The lag is refined below a grid step (0.2 m and 0.167 m here).
  EXPECT_NEAR(r.shifts[1], -7.3, 0.1);
  EXPECT_GT(r.correlations[1], 0.8);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(RoadMerge, BadEstimatesNameLineAndColumn) {
  auto table = [](const std::string& text) { return parse_csv_table(text, "e.csv"); };
  std::string good = "x,z,z_sd\n";
  for (int i = 0; i < 20; ++i) good += fmt::format("{},{},0.001\n", 0.2 * i, 0.001 * i);
  EXPECT_NO_THROW(road_estimate_from_table(table(good)));
  auto expect = [&](const std::string& text, int line, const std::string& field) {
    try {
      road_estimate_from_table(table(text));
      ADD_FAILURE() << "accepted: " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  std::string no_sd = "x,z\n";
  for (int i = 0; i < 20; ++i) no_sd += fmt::format("{},0\n", 0.2 * i);
  expect(no_sd, 1, "z");
  std::string bad_sd = good;
  bad_sd.replace(bad_sd.find("0.001\n", bad_sd.find("\n0.6")), 5, "-1.00");  // row 4 (line 5)
  expect(bad_sd, 5, "z_sd");
  std::string uneven = good;
  uneven.replace(uneven.find("\n1,"), 3, "\n1.1,");  // row 6 (line 7)
  expect(uneven, 7, "x");
  RoadEstimate e = road_estimate_from_table(table(good)), two = e;
  two.tracks = {"left"};
  EXPECT_THROW(merge_road_estimates({e, two}, {}), InputError);
  RoadEstimate far = e;
  far.x0 += 100;
  EXPECT_THROW(merge_road_estimates({e, far}, {}), InputError);  // a gap between them
}

}  // namespace
}  // namespace roughride
