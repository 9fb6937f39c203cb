// The road from the ride, closed loop: a built-in vehicle driven by the
// time-domain engine over a road made by the FFT generator (sum of
// sinusoids, not the estimator's Ornstein–Uhlenbeck prior), its record
// sampled as a phone would (100 Hz, white noise, a constant bias), then
// `infer_road` on it; the estimate's IRI per 100 m against the true road's.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/road_estimator.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/road_inference.hpp"
#include "road_inference_util.hpp"

namespace roughride {
namespace {

using testing_util::Drive;
using testing_util::drive;

// The true road's IRI per segment over the record's span (the estimate's grid).
std::vector<IriSegment> true_segments(const Drive& d, int track, double x0, double dx, std::size_t points,
                                      double segment) {
  std::vector<double> z(points);
  for (std::size_t k = 0; k < points; ++k) z[k] = sample_track(d.road, track, x0 + double(k) * dx).elevation;
  return iri_segments(z, dx, segment, x0);
}

struct Score {
  double mean_abs_error = 0;  // of the segment IRIs, relative
  double covered = 0;         // share of segments whose true IRI lies in the 95 % interval
  double whole_error = 0;     // of the whole track's IRI, relative
};

Score score(const Drive& d, const RoadInferenceResult& r, int track) {
  const auto truth = true_segments(d, track, r.profile.x0, r.profile.dx, r.profile.samples(), 100.0);
  const auto& est = r.segments[std::size_t(track)];
  EXPECT_EQ(truth.size(), est.size());
  Score s;
  double sum_true = 0, sum_est = 0;
  for (std::size_t i = 0; i < std::min(truth.size(), est.size()); ++i) {
    s.mean_abs_error += std::abs(est[i].iri - truth[i].iri) / truth[i].iri;
    s.covered += (truth[i].iri >= est[i].lo && truth[i].iri <= est[i].hi) ? 1.0 : 0.0;
    sum_true += truth[i].iri;
    sum_est += est[i].iri;
  }
  s.mean_abs_error /= double(truth.size());
  s.covered /= double(truth.size());
  s.whole_error = std::abs(sum_est - sum_true) / sum_true;
  return s;
}

TEST(RoadInference, QuarterCarBodyAccelerometerRecoversIriPer100m) {
  const Model model = load_model("quarter-car");
  const Drive d = drive(model, "iso8608:C", 1000, 72, {"body.az"}, 100, 0.03, 0.2, 11);
  RoadInferenceOptions o;
  o.noise = {{"body.az", 0.03}};
  const RoadInferenceResult r = infer_road(model, d.record, o);
  const Score s = score(d, r, 0);
  std::cerr << "quarter car, 72 km/h, class C, body.az 100 Hz: segment error " << 100 * s.mean_abs_error
            << " %, covered " << 100 * s.covered << " %, whole " << 100 * s.whole_error << " %\n";
  // A body accelerometer at 0.03 m/s² sees the IRI band well at 72 km/h
  // (the published Kalman estimates reach 1–10 % of a profiler). Measured:
  // 2.3 % per 100 m on the default grid (0.2 m, one record sample), 70 % of
  // the segments' true IRI inside their 95 % interval: the engine's road has
  // content finer than the grid, which the vehicle feels and the grid cannot
  // hold (the likelihood counts it as extra noise, 0.09 m/s² here). 6 % per
  // 100 m leaves room for that and for the sampling of 64 draws (≈ 2 %).
  EXPECT_LT(s.mean_abs_error, 0.06);
  EXPECT_LT(s.whole_error, 0.05);
  EXPECT_GT(r.fit[0].r2, 0.9);
  // On a 0.1 m grid the grid's part of the error shrinks.
  o.dx = 0.1;
  const Score fine = score(d, infer_road(model, d.record, o), 0);
  std::cerr << "  on a 0.1 m grid: segment error " << 100 * fine.mean_abs_error << " %, covered " << 100 * fine.covered
            << " %\n";
  EXPECT_LT(fine.mean_abs_error, 0.03);
  EXPECT_GE(fine.covered, 0.6);
}

TEST(RoadInference, TruckWithTrailerFromTheTractorFrame) {
  // Two axles of a tractor and two of a trailer on one track, the road
  // between them a delay line; a sensor on the tractor's axle-1 suspension
  // travel, 200 Hz: the 10 % target of a telematics unit.
  const Model model = load_model("truck-trailer-9dof", {{"c_tire", 0.0}});
  const Drive d = drive(model, "iso8608:C", 800, 72, {"susp1.travel", "susp3.travel"}, 100, 0.0005, 0.0, 21);
  RoadInferenceOptions o;
  o.noise = {{"susp1.travel", 0.0005}, {"susp3.travel", 0.0005}};
  o.draws = 32;
  const RoadInferenceResult r = infer_road(model, d.record, o);
  const Score s = score(d, r, 0);
  std::cerr << "truck-trailer, 72 km/h, class C, susp1/susp3 travel: segment error " << 100 * s.mean_abs_error
            << " %, whole " << 100 * s.whole_error << " %\n";
  EXPECT_LT(s.mean_abs_error, 0.10);
  EXPECT_LT(s.whole_error, 0.08);
}

TEST(RoadInference, SeatAloneOnTheTruck) {
  // A suspended seat filters much of the IRI band: what the seat does not
  // see comes from the prior, whose level is itself an estimate. The
  // interval must say so (and the output warn) rather than print a
  // confident IRI. Measured: 1.5 % error of the whole record's IRI with a
  // 95 % interval of ±16 % (before the level's uncertainty was counted the
  // interval claimed ±3.4 % around an IRI 10 % off).
  const Model model = load_model("truck-trailer-9dof", {{"c_tire", 0.0}});
  const Drive d = drive(model, "iso8608:C", 600, 72, {"seat.az"}, 100, 0.03, 0.0, 23);
  RoadInferenceOptions o;
  o.noise = {{"seat.az", 0.03}};
  o.draws = 32;
  const RoadInferenceResult r = infer_road(model, d.record, o);
  const double half = 0.5 * (r.iri[0].hi - r.iri[0].lo) / r.iri[0].iri;
  const Score sc = score(d, r, 0);
  std::cerr << "seat only: IRI interval ±" << 100 * half << " %, segment error " << 100 * sc.mean_abs_error
            << " %, whole " << 100 * sc.whole_error << " %\n";
  EXPECT_LT(sc.whole_error, 0.15);
  EXPECT_LT(half, 0.5);
  double truth = 0;
  {
    std::vector<double> z(r.profile.samples());
    for (std::size_t k = 0; k < z.size(); ++k)
      z[k] = sample_track(d.road, 0, r.profile.x0 + double(k) * r.profile.dx).elevation;
    truth = iri(z, r.profile.dx);
  }
  EXPECT_GE(truth, r.iri[0].lo);
  EXPECT_LE(truth, r.iri[0].hi);
  EXPECT_GT(half, 0.1);  // the seat does not pin the IRI: the interval is wide…
  EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
    return w.find("determines its IRI only to") != std::string::npos;
  }));
  // …where the tractor's suspension travel pins it (the test above).
}

TEST(RoadInference, TwoTracksFromTheFourWheelsOfASmallCar) {
  // The Mini Baja (two axles, 1.525 m apart, left and right tracks) with
  // an accelerometer on each hub, the model file's two left ones and two
  // added on the right; a class B road of two correlated tracks at 36 km/h
  // (on class C the light car's wheels leave the road, which no linear
  // model explains). The wheels read the road directly (k_tyre/m_wheel ≈
  // 6000 s⁻²), so the default grid is a whole fraction of the wheelbase
  // near the record's step (0.1017 m here): the rear axle on grid points.
  std::ifstream in(std::string(ROUGHRIDE_SOURCE_DIR) + "/models/mini-baja.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.insert(yaml.find("channels:\n") + 10,
              "  fr_wheel.az: {quantity: acceleration, point: hub_fr, axis: z}\n"
              "  rr_wheel.az: {quantity: acceleration, point: hub_rr, axis: z}\n");
  const std::string path = ::testing::TempDir() + "/mini-baja-four-hubs.yaml";
  std::ofstream(path) << yaml;
  const Model model = load_model(path);
  const std::vector<std::string> ch{"front_wheel.az", "rear_wheel.az", "fr_wheel.az", "rr_wheel.az"};
  const Drive d = drive(model, "iso8608:B", 600, 36, ch, 100, 0.05, 0.1, 51, 2);
  RoadInferenceOptions o;
  for (const auto& c : ch) o.noise.emplace_back(c, 0.05);
  o.draws = 16;
  const RoadInferenceResult r = infer_road(model, d.record, o);
  ASSERT_EQ(r.profile.track_names, (std::vector<std::string>{"left", "right"}));
  EXPECT_NEAR(r.profile.dx, 1.525 / 15.0, 1e-9);
  ASSERT_TRUE(r.mri.has_value());
  for (int t = 0; t < 2; ++t) {
    const Score s = score(d, r, t);
    std::cerr << "mini baja, 36 km/h, class B, four hubs: track " << r.profile.track_names[std::size_t(t)]
              << " segment error " << 100 * s.mean_abs_error << " %, whole " << 100 * s.whole_error << " %\n";
    // Measured: 1.7–1.8 % per 100 m, the whole record within 1.2 %; the hubs'
    // accelerations see the IRI band well, so the bounds are those of the
    // quarter car above.
    EXPECT_LT(s.mean_abs_error, 0.06);
    EXPECT_LT(s.whole_error, 0.05);
  }
  for (const ChannelFit& f : r.fit) EXPECT_GT(f.r2, 0.95) << f.name;
}

TEST(RoadInference, BadRecordsNameLineAndField) {
  const Model model = load_model("quarter-car");
  DriveRecordOptions o;
  o.channels = {"body.az"};
  o.speed = 20.0;
  auto table = [](const std::string& text) { return parse_csv_table(text, "rec.csv"); };
  std::string good = "t,body.az\n";
  for (int i = 0; i < 20; ++i) good += std::to_string(0.01 * i) + ",0.1\n";
  EXPECT_NO_THROW(drive_record_from_table(table(good), model, o));
  auto expect_error = [&](const std::string& text, const DriveRecordOptions& opt, int line, const std::string& field) {
    try {
      drive_record_from_table(table(text), model, opt);
      ADD_FAILURE() << "accepted: " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "rec.csv");
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  std::string back = good;
  back.replace(back.find("0.050000,"), 9, "0.030000,");  // row 6 (line 7) goes back in time
  expect_error(back, o, 7, "t");
  std::string gap = "t,body.az\n";
  for (int i = 0; i < 20; ++i) gap += std::to_string(0.01 * i + (i >= 5 ? 0.5 : 0.0)) + ",0.1\n";
  expect_error(gap, o, 7, "t");  // row 5 (line 7) comes 0.51 s after row 4
  DriveRecordOptions other = o;
  other.channels = {"wheel.jerk"};
  expect_error(good, other, 1, "wheel.jerk");
  std::string with_v = "t,body.az,v\n";
  for (int i = 0; i < 20; ++i) with_v += std::to_string(0.01 * i) + ",0.1," + (i == 9 ? "0" : "20") + "\n";
  expect_error(with_v, o, 11, "v");
  DriveRecordOptions none = o;
  none.speed.reset();
  expect_error(good, none, 1, "--speed");
  EXPECT_THROW(parse_csv_table("t,body.az\n0,nan\n", "rec.csv"), InputError);
}

}  // namespace
}  // namespace roughride

namespace roughride {
namespace {

// The estimator's discrete model (transition, measurement rows, the road as
// a delay line) driven by the true road on its grid reproduces the
// time-domain engine's channels: the model the filter inverts is the one
// the engine integrates.
TEST(RoadEstimator, DiscreteModelReproducesTheEngineOnTheTrueRoad) {
  // Without tyre damping: with it the dynamic tyre force follows the road's
  // slope at the engine's 0.05 m knots, which a 0.2 m grid cannot carry.
  const Model model = load_model("truck-trailer-9dof", {{"c_tire", 0.0}});
  const Drive d = drive(model, "iso8608:C", 300, 72, {"seat.az", "tire1.force", "tire4.force"}, 100, 0.0, 0.0, 3);
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("seat.az"), model.find_channel("tire1.force"), model.find_channel("tire4.force")};
  o.noise_sd = {1, 1, 1};
  o.lag = 0;
  RoadEstimator est(model, o);
  const int nt = int(model.tires.size());
  auto road = [&](double s) { return sample_track(d.road, 0, std::max(0.0, s)).elevation; };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(est.linear_model().a.rows()), r(nt), rn(nt), rate(nt);
  const double h = o.dx / o.speed;
  const auto& tr = est.transition(h);
  double worst[3] = {0, 0, 0}, scale[3] = {0, 0, 0};
  for (std::size_t k = 0; k + 1 < d.record.t.size(); ++k) {
    const double s = double(k) * o.dx;
    for (int i = 0; i < nt; ++i) {
      const double at = s - model.tires[std::size_t(i)].offset;
      r[i] = road(at);
      rn[i] = road(at + o.dx);
      rate[i] = o.speed * (road(at + o.dx) - road(at - o.dx)) / (2 * o.dx);
    }
    if (s > 60) {  // after the start's transient (the engine starts on the road, this at rest)
      for (int c = 0; c < 3; ++c) {
        const auto& row = est.measurement_row(c);
        const double pred = row.on_state.dot(x) + row.on_road.dot(r) + row.on_rate.dot(rate);
        worst[c] = std::max(worst[c], std::abs(pred - d.record.channels[std::size_t(c)][k]));
        scale[c] = std::max(scale[c], std::abs(d.record.channels[std::size_t(c)][k]));
      }
    }
    x = tr.phi * x + tr.g_road * r + tr.g_rate * ((rn - r) / h);
  }
  // Measured: 2.6 % of the peak (seat), 4.3 % (tyre forces): the road's
  // content shorter than the 0.2 m grid, which the engine reads at 0.05 m.
  for (int c = 0; c < 3; ++c) EXPECT_LT(worst[c], 0.06 * scale[c]) << c << " " << worst[c] << " " << scale[c];
}

}  // namespace
}  // namespace roughride

namespace roughride {
namespace {

// The filter on a record made by its own model (the Ornstein–Uhlenbeck road
// on the grid, the discrete vehicle, white sensor noise): the innovations
// have unit normalised variance and are white, and the smoothed σ covers
// the true road as a Gaussian's σ does (68 % within 1 σ, 95 % within 2 σ).
TEST(RoadEstimator, ConsistentOnItsOwnModel) {
  const Model model = load_model("quarter-car");
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az")};
  o.noise_sd = {0.03};
  o.prior_gd = 256e-6;
  o.lag = 30;
  RoadEstimator est(model, o);
  const double beta = 2 * M_PI / o.leak_wavelength, a = std::exp(-beta * o.dx);
  const double stationary = 2 * M_PI * M_PI * 0.01 * o.prior_gd / (2 * beta);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const std::size_t n = 20000;
  std::vector<double> z(n + 2);
  z[0] = std::sqrt(stationary) * n01(rng);
  for (std::size_t k = 1; k < z.size(); ++k) z[k] = a * z[k - 1] + std::sqrt(stationary * (1 - a * a)) * n01(rng);
  const double h = o.dx / o.speed;
  const auto tr = est.transition(h);
  const auto& row = est.measurement_row(0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(tr.phi.rows()), r(1), rate(1);
  // Settle the vehicle on the first 2000 points without measuring.
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k) {
    r[0] = z[k];
    rate[0] = o.speed * (z[k + 1] - (k > 0 ? z[k - 1] : z[k])) / (2 * o.dx);
    y[k] = row.on_state.dot(x) + row.on_road.dot(r) + row.on_rate.dot(rate) + 0.03 * n01(rng);
    x = tr.phi * x + tr.g_road * r + tr.g_rate * ((z[k + 1] - z[k]) / h);
  }
  std::size_t within1 = 0, within2 = 0, counted = 0;
  const std::size_t skip = 2000;
  const auto sink = [&](const RoadEstimateExit& e) {
    if (e.index < std::int64_t(skip) || e.index >= std::int64_t(n)) return;
    const double err = std::abs(e.mean[0] - z[std::size_t(e.index)]), sd = std::sqrt(e.variance[0]);
    within1 += err < sd;
    within2 += err < 2 * sd;
    ++counted;
  };
  for (std::size_t k = 0; k < n; ++k) sink(est.step(std::span<const double>(&y[k], 1), o.speed, k + 1 < n ? h : 0.0));
  est.finish(sink);
  const InnovationStatistics s = est.innovations(0);
  std::cerr << "nis " << s.normalised_variance << " white " << s.whiteness << " 1σ " << double(within1) / counted
            << " 2σ " << double(within2) / counted << "\n";
  EXPECT_NEAR(s.normalised_variance, 1.0, 0.1);
  EXPECT_LT(s.whiteness, 0.1);
  EXPECT_NEAR(double(within1) / double(counted), 0.68, 0.1);
  EXPECT_NEAR(double(within2) / double(counted), 0.95, 0.05);
}

}  // namespace
}  // namespace roughride

namespace roughride {
namespace {

// The block reader against the whole-file reader: the same rows, the same
// numbers, for block sizes that cut the record anywhere (a speed from `x`
// needs the next row; the gap rule's step is fixed after 4 096 steps).
TEST(DriveRecordReader, BlocksOfAnySizeGiveTheWholeRecord) {
  const Model model = load_model("quarter-car");
  const auto dir = std::filesystem::path(::testing::TempDir());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (const char* kind : {"x", "v", "speed"}) {
    std::string text = std::string("# a comment line\nt,body.az") +
                       (std::string(kind) == "speed" ? "" : std::string(",") + kind) + "\n";
    double t = 0, x = 0;
    for (int i = 0; i < 9000; ++i) {
      const double v = 20.0 + 2.0 * std::sin(0.001 * i);
      t += 0.01 * (1.0 + 0.1 * std::sin(0.37 * i));
      x += v * 0.01;
      text += fmt::format("{:.6f},{:.6g}", t, 0.3 * n01(rng));
      if (std::string(kind) == "x") text += fmt::format(",{:.6f}", x);
      if (std::string(kind) == "v") text += fmt::format(",{:.6f}", v);
      text += (i % 1000 == 17 ? "\n\n" : "\n");  // blank lines count in the line numbers
    }
    const std::string path = (dir / (std::string("blocks-") + kind + ".csv")).string();
    std::ofstream(path) << text;
    DriveRecordOptions o;
    o.channels = {"body.az"};
    o.speed = 20.0;
    o.input_g = true;
    const DriveRecord whole = read_drive_record(path, model, o);
    for (std::size_t block : {std::size_t(1), std::size_t(7), std::size_t(4096), std::size_t(5000), std::size_t(20000)}) {
      DriveRecordReader reader(path, model, o);
      DriveRecord all, part;
      all.channels.resize(1);
      while (reader.next(part, block)) {
        all.t.insert(all.t.end(), part.t.begin(), part.t.end());
        all.lines.insert(all.lines.end(), part.lines.begin(), part.lines.end());
        all.position.insert(all.position.end(), part.position.begin(), part.position.end());
        all.speed.insert(all.speed.end(), part.speed.begin(), part.speed.end());
        all.channels[0].insert(all.channels[0].end(), part.channels[0].begin(), part.channels[0].end());
        EXPECT_EQ(part.notes, whole.notes);
        EXPECT_EQ(part.scale, whole.scale);
      }
      EXPECT_EQ(all.t, whole.t) << kind << " " << block;
      EXPECT_EQ(all.lines, whole.lines) << kind << " " << block;
      EXPECT_EQ(all.position, whole.position) << kind << " " << block;
      EXPECT_EQ(all.speed, whole.speed) << kind << " " << block;
      EXPECT_EQ(all.channels[0], whole.channels[0]) << kind << " " << block;
    }
  }
  // An error past the first block names its line, as the whole reader does.
  std::string text = "t,body.az\n";
  for (int i = 0; i < 6000; ++i) text += fmt::format("{:.4f},0.1\n", 0.01 * i + (i >= 5000 ? 0.5 : 0.0));
  const std::string path = (dir / "blocks-gap.csv").string();
  std::ofstream(path) << text;
  DriveRecordOptions o;
  o.channels = {"body.az"};
  o.speed = 20.0;
  for (bool blocks : {false, true}) {
    try {
      if (blocks) {
        DriveRecordReader reader(path, model, o);
        DriveRecord part;
        while (reader.next(part, 100)) {
        }
      } else {
        read_drive_record(path, model, o);
      }
      ADD_FAILURE() << "a gap accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 5002) << e.what();  // row 5000 (line 5002) comes 0.51 s after its predecessor
      EXPECT_EQ(e.field(), "t");
    }
  }
}

}  // namespace
}  // namespace roughride

namespace roughride {
namespace {

// The road from a file read in blocks against the same record in memory:
// the same result, bit for bit, for any block size. The record is longer
// than the first stretch the choices come from (5 km), so the run goes on
// past it; the draws are few to keep it quick.
TEST(RoadInference, AFileReadInBlocksGivesTheSameRoad) {
  const Model model = load_model("quarter-car");
  const Drive d = drive(model, "iso8608:C", 6000, 90, {"body.az"}, 100, 0.03, 0.2, 61);
  const std::string path = ::testing::TempDir() + "/blocks-ride.csv";
  {
    std::ofstream f(path);
    f << "t,x,body.az\n";
    for (std::size_t i = 0; i < d.record.t.size(); ++i)
      f << fmt::format("{:.17g},{:.17g},{:.17g}\n", d.record.t[i], d.record.position[i], d.record.channels[0][i]);
  }
  DriveRecordOptions ro;
  ro.channels = {"body.az"};
  RoadInferenceOptions o;
  o.noise = {{"body.az", 0.03}};
  o.draws = 4;
  const RoadInferenceResult whole = infer_road(model, read_drive_record(path, model, ro), o);
  EXPECT_GT(whole.length, 5500.0);
  for (std::size_t block : {std::size_t(997), std::size_t(65536)}) {
    const RoadInferenceResult r = infer_road_file(model, path, ro, o, block);
    EXPECT_EQ(road_inference_json(r).dump(), road_inference_json(whole).dump()) << block;
    ASSERT_EQ(r.profile.tracks.size(), 1u);
    EXPECT_EQ(r.profile.tracks[0], whole.profile.tracks[0]) << block;
    EXPECT_EQ(r.sd[0], whole.sd[0]) << block;
  }
}

}  // namespace
}  // namespace roughride
