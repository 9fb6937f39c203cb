#include "roughride/study/impact.hpp"
#include "roughride/road/smoothing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "roughride/assess/energy.hpp"
#include "roughride/assess/road_damage.hpp"
#include "roughride/assess/tire_loads.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride {
namespace {

// The seat channel for one axis: the one named on the command line, else
// for z the automatic seat channel of the frequency-domain analysis (first
// vertical acceleration named seat…, else the first vertical acceleration),
// for x/y `seat.ax`/`seat.ay` and for roll/pitch `seat.aroll`/`seat.apitch`
// (an angular acceleration) when the model has them.
int find_seat_channel(const Model& m, const std::string& requested, const char* axis) {
  if (!requested.empty()) {
    const int i = m.find_channel(requested);
    if (i < 0) throw InputError("", 0, fmt::format("--seat-{}", axis), fmt::format("model '{}' has no channel '{}'", m.name, requested));
    return i;
  }
  const std::string a(axis);
  if (a == "z") return seat_channel(m, acceleration_weightings(m));
  const bool rotation = a == "roll" || a == "pitch";
  const int i = m.find_channel(fmt::format("seat.a{}", axis));
  if (i < 0) return -1;
  const Channel& c = m.channels[std::size_t(i)];
  return c.quantity == ChannelQuantity::acceleration && (!rotation || c.rotational) ? i : -1;
}

// The seat axes in report order, each with its ISO 2631-1 weighting
// (human-vibration.md §2: Wd for x and y, Wk for z, We for rotations).
constexpr std::size_t kSeatAxes = 5;
constexpr std::size_t kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4;
constexpr const char* kSeatAxisName[kSeatAxes] = {"x", "y", "z", "roll", "pitch"};
constexpr Weighting kSeatAxisWeighting[kSeatAxes] = {Weighting::Wd, Weighting::Wd, Weighting::Wk, Weighting::We,
                                                     Weighting::We};

// Sums of the seat accelerations per axis: unweighted r.m.s. = √(Σa²/n),
// a_w = √(Σa_w²/n), VDV = (Σa_w⁴·dt)^¼. An axis the model lacks adds zeros.
struct SeatSums {
  std::array<long double, kSeatAxes> raw2{}, w2{}, w4{};
  std::size_t n = 0;
  void add(const std::array<double, kSeatAxes>& raw, const std::array<double, kSeatAxes>& w) {
    for (std::size_t a = 0; a < kSeatAxes; ++a) {
      const long double ww = (long double)w[a] * w[a];
      raw2[a] += (long double)raw[a] * raw[a];
      w2[a] += ww;
      w4[a] += ww * ww;
    }
    ++n;
  }
};

// Per-segment accumulators (streaming).
struct SegmentAccumulators {
  std::vector<TireLoadAccumulator> loads;
  std::vector<RoadDamageAccumulator> damage;
  DissipationAccumulator energy;
  SeatSums seat;
  double drive_energy = 0;  // J, cruise: the drive's work (sampled sum)
  DissipationSplit heat;    // J/s summed over samples: the split of `energy` by where it goes
  SegmentAccumulators(const std::vector<double>& static_loads, double dt, double exponent) : energy(dt) {
    RoadDamageOptions ro;
    ro.exponent = exponent;
    for (double s : static_loads) {
      loads.emplace_back(s, dt);
      damage.emplace_back(s, ro);
    }
  }
};

// Records of `stride` doubles handed from a producer to a consumer in
// blocks, in order: on a second thread (workers = 1), or inline (workers = 0,
// the consumer runs when a block fills). Blocks are recycled, so the run
// allocates a handful of them whatever its length. An exception in the
// consumer is rethrown to the producer by next() or finish().
class BlockPipeline {
 public:
  using Consumer = std::function<void(const double* records, std::size_t count)>;
  BlockPipeline(std::size_t stride, int workers, Consumer consumer)
      : stride_(stride), consumer_(std::move(consumer)), threaded_(workers > 0) {
    current_.reserve(kBlock * stride_);
    if (threaded_) worker_ = std::thread([this] { work(); });
  }
  ~BlockPipeline() {
    if (worker_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        closed_ = true;
      }
      ready_.notify_all();
      worker_.join();
    }
  }
  BlockPipeline(const BlockPipeline&) = delete;
  BlockPipeline& operator=(const BlockPipeline&) = delete;

  // Space for the next record.
  double* next() {
    if (current_.size() + stride_ > kBlock * stride_) hand_over();
    current_.resize(current_.size() + stride_);
    return current_.data() + current_.size() - stride_;
  }
  // Hands over what is left and waits until everything is consumed.
  void finish() {
    hand_over();
    if (!threaded_) return;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      closed_ = true;
      ready_.notify_all();
      done_.wait(lock, [this] { return queue_.empty() && !busy_; });
    }
    worker_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr std::size_t kBlock = 4096;  // records per block

  void hand_over() {
    if (current_.empty()) return;
    if (!threaded_) {
      consumer_(current_.data(), current_.size() / stride_);
      current_.clear();
      return;
    }
    std::vector<double> fresh;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // At most two blocks in flight: the producer waits rather than queue the whole run.
      done_.wait(lock, [this] { return queue_.size() < 2 || error_; });
      if (error_) std::rethrow_exception(error_);
      queue_.push_back(std::move(current_));
      if (!spare_.empty()) {
        fresh = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    ready_.notify_one();
    fresh.clear();
    fresh.reserve(kBlock * stride_);
    current_ = std::move(fresh);
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      ready_.wait(lock, [this] { return !queue_.empty() || closed_; });
      if (queue_.empty()) return;
      std::vector<double> block = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      lock.unlock();
      try {
        if (!error_) consumer_(block.data(), block.size() / stride_);
      } catch (...) {
        lock.lock();
        error_ = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      busy_ = false;
      spare_.push_back(std::move(block));
      done_.notify_all();
    }
  }

  std::size_t stride_;
  Consumer consumer_;
  bool threaded_;
  std::vector<double> current_;
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable ready_, done_;
  std::deque<std::vector<double>> queue_;
  std::vector<std::vector<double>> spare_;
  bool closed_ = false, busy_ = false;
  std::exception_ptr error_;
};

// No verdict from NaN: every reported figure must be finite.
void check_figures_finite(const ImpactFigures& f) {
  const std::pair<const char*, double> figures[] = {
      {"a_w", f.aw}, {"a_v", f.av}, {"A(8) from a_v", f.a8_av}, {"VDV", f.vdv}, {"A(8)", f.a8}, {"comfort a_v", f.av_comfort},
      {"DLC", f.dlc}, {"lift-off share", f.lift_off_share}, {"minimum tyre load", f.min_tire_load},
      {"road-damage factor", f.road_damage_factor}, {"energy per km", f.energy_per_km}, {"HRI", f.hri}};
  for (const auto& [what, v] : figures)
    if (!std::isfinite(v))
      throw NumericalError(fmt::format("the {} of segment {:g} to {:g} m is not finite: the response diverged or "
                                       "overflowed, so no verdict is given",
                                       what, f.start_m, f.end_m));
  for (const auto& a : f.seat_axes)
    if (!std::isfinite(a.rms) || !std::isfinite(a.aw) || !std::isfinite(a.vdv))
      throw NumericalError(fmt::format("the seat {} figures of segment {:g} to {:g} m are not finite", a.axis,
                                       f.start_m, f.end_m));
  for (double v : f.iri)
    if (!std::isfinite(v))
      throw NumericalError(fmt::format("the IRI of segment {:g} to {:g} m is not finite", f.start_m, f.end_m));
}

void check_report_finite(const ImpactReport& r) {
  for (const auto& f : r.segments) check_figures_finite(f);
  check_figures_finite(r.total);
  for (const auto& f : r.fatigue)
    if (!std::isfinite(f.result.pseudo_damage) || !std::isfinite(f.result.equivalent_range))
      throw NumericalError(fmt::format("the fatigue sums of {} '{}' are not finite", f.kind, f.name));
}

}  // namespace

ImpactReport assess_impact(const Model& model, const RoadProfile& road, const SimulationOptions& simulation,
                           const ImpactOptions& options) {
  ImpactReport report;
  report.model = model.name;
  report.road = road.source;
  report.speed = simulation.speed;
  report.tracks = road.track_names;
  report.tire_names = model.tire_names;
  if (model.tires.empty()) throw InputError(model.source, 0, "tires", "the impact report needs a model with tyres");

  const std::string* requested[kSeatAxes] = {&options.seat_x, &options.seat_y, &options.seat_z, &options.seat_roll,
                                              &options.seat_pitch};
  std::array<int, kSeatAxes> seat{};  // channel per axis, −1 = none
  for (std::size_t a = 0; a < kSeatAxes; ++a) seat[a] = find_seat_channel(model, *requested[a], kSeatAxisName[a]);
  if (seat[kZ] < 0)
    throw InputError(model.source, 0, "channels",
                     "no vertical acceleration channel to judge as the seat; name one with --seat-z");
  report.seat_channel = model.channels[std::size_t(seat[kZ])].name;

  // The simulation reports the seat channels in the order z, x, y, roll,
  // pitch (z first, as before the rotations were added).
  SimulationOptions opt = simulation;
  opt.channels.clear();
  std::array<int, kSeatAxes> column{};  // column of each axis in the sample, −1 = none
  column.fill(-1);
  for (std::size_t a : {kZ, kX, kY, kRoll, kPitch})
    if (seat[a] >= 0) {
      column[a] = int(opt.channels.size());
      opt.channels.push_back(seat[a]);
    }

  const double dt = 1.0 / opt.rate;  // s
  const double length = opt.distance > 0 ? opt.distance : road.length();
  const double seg = options.segment_length > 0 ? options.segment_length : length;
  const std::size_t nseg = std::max<std::size_t>(1, std::size_t(std::ceil(length / seg - 1e-9)));

  // Seat weighting: the exact FFT realisation over the whole record (held in
  // memory, ~60 bytes per sample) for runs up to an hour; beyond that, at
  // rates of 1 kHz and more, the causal IIR realisation streams sample by
  // sample (no record held; within 0.8 % of the analog weighting at 1 kHz).
  const double total_time = opt.duration > 0 ? opt.duration : length / opt.speed;
  const bool stream = options.seat_weighting == ImpactOptions::SeatWeighting::streaming ||
                      (options.seat_weighting == ImpactOptions::SeatWeighting::automatic && opt.rate >= 1000.0 &&
                       total_time > 3600.0);
  std::vector<WeightingFilter> filter;
  for (std::size_t a = 0; a < kSeatAxes; ++a) filter.emplace_back(kSeatAxisWeighting[a], opt.rate);

  // The static loads are known only after the run's static solve; the
  // accumulators are created at the first sample.
  std::vector<SegmentAccumulators> acc;
  std::vector<SegmentAccumulators> whole_storage;
  SegmentAccumulators* whole = nullptr;
  std::array<std::vector<double>, kSeatAxes> record;  // seat record per axis (FFT weighting only)
  std::vector<std::size_t> segment_begin;   // first sample of each segment
  std::size_t samples = 0;
  std::size_t current = 0;                  // segment of the latest sample
  double next_progress = 0.1;
  if (!(options.sn_exponent > 0) || !std::isfinite(options.sn_exponent))
    throw InputError("", 0, "--sn-exponent", "the S-N exponent must be a positive number");
  FatigueOptions fatigue_options;
  fatigue_options.curve.m = options.sn_exponent;
  std::vector<FatigueAccumulator> tire_fatigue(model.tires.size(), FatigueAccumulator(fatigue_options));
  std::vector<FatigueAccumulator> element_fatigue(model.elements.size(), FatigueAccumulator(fatigue_options));

  // The run as records of what the assessments read, one per output sample:
  // x, the seat channels, the heat split, the drive power, the tyre loads and
  // the element forces. The simulation produces them in blocks; the
  // accumulations (rainflow, load statistics, seat sums) consume them in the
  // same order on a second thread when there is one, so the figures are the
  // same whatever the thread count.
  const std::size_t nt = model.tires.size(), ne = model.elements.size();
  const std::size_t stride = 1 + kSeatAxes + 4 + nt + ne;
  const auto consume = [&](const double* rec) {
    const double x = rec[0];
    const double* raw_in = rec + 1;
    const double* heat = rec + 1 + kSeatAxes;  // dampers, friction, tires, drive power
    const double* loads = heat + 4;
    const double* forces = loads + nt;
    const std::size_t k = std::min(nseg - 1, std::size_t(std::max(0.0, x - road.x0) / seg));
    for (; current < k; ++current) segment_begin[current + 1] = samples;
    ++samples;
    std::array<double, kSeatAxes> raw{}, weighted{};
    for (std::size_t a = 0; a < kSeatAxes; ++a) raw[a] = raw_in[a];
    if (stream) {
      for (std::size_t a = 0; a < kSeatAxes; ++a)
        if (column[a] >= 0) weighted[a] = filter[a].process(raw[a]);
      acc[k].seat.add(raw, weighted);
      whole->seat.add(raw, weighted);
    } else {
      for (std::size_t a = 0; a < kSeatAxes; ++a)
        if (column[a] >= 0) record[a].push_back(raw[a]);
    }
    for (DissipationSplit* h : {&acc[k].heat, &whole->heat}) {
      h->dampers += heat[0];
      h->friction += heat[1];
      h->tires += heat[2];
    }
    const double p = heat[0] + heat[1] + heat[2];
    for (std::size_t e = 0; e < ne; ++e) element_fatigue[e].add(forces[e]);
    for (std::size_t i = 0; i < nt; ++i) {
      tire_fatigue[i].add(loads[i]);
      acc[k].loads[i].add(loads[i]);
      acc[k].damage[i].add(loads[i]);
      whole->loads[i].add(loads[i]);
      whole->damage[i].add(loads[i]);
    }
    acc[k].energy.add_power(p);
    whole->energy.add_power(p);
    acc[k].drive_energy += heat[3] * dt;
    whole->drive_energy += heat[3] * dt;
  };
  const bool second_thread = options.jobs > 1 || (options.jobs == 0 && std::thread::hardware_concurrency() > 1);
  BlockPipeline pipeline(stride, second_thread ? 1 : 0, [&](const double* rec, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) consume(rec + i * stride);
  });
  simulate_detailed(model, &road, opt, [&](double t, double x, std::span<const double> v, const Workspace& ws) {
    if (acc.empty()) {
      std::vector<double> static_loads(ws.tire_load.data(), ws.tire_load.data() + ws.tire_load.size());
      for (std::size_t k = 0; k < nseg; ++k) acc.emplace_back(static_loads, dt, options.damage_exponent);
      whole_storage.emplace_back(static_loads, dt, options.damage_exponent);
      whole = &whole_storage.front();
      segment_begin.assign(nseg + 1, 0);
    }
    double* rec = pipeline.next();
    rec[0] = x;
    for (std::size_t a = 0; a < kSeatAxes; ++a) rec[1 + a] = column[a] >= 0 ? v[std::size_t(column[a])] : 0.0;
    const DissipationSplit split = dissipated_power_split(model, ws);
    double* heat = rec + 1 + kSeatAxes;
    heat[0] = split.dampers;
    heat[1] = split.friction;
    heat[2] = split.tires;
    heat[3] = ws.drive_power;
    double* loads = heat + 4;
    double* forces = loads + nt;
    for (std::size_t i = 0; i < nt; ++i) loads[i] = ws.tire_load[Eigen::Index(i)];
    for (std::size_t e = 0; e < ne; ++e) forces[e] = ws.element_force[Eigen::Index(e)];
    if (options.progress && t >= next_progress * total_time) {
      options.progress(t / total_time);
      next_progress += 0.01;
    }
  });
  pipeline.finish();
  for (; current < nseg; ++current) segment_begin[current + 1] = samples;

  if (!stream) {
    // Weight the whole record once, then add each sample to its segment.
    std::array<std::vector<double>, kSeatAxes> weighted;
    for (std::size_t a = 0; a < kSeatAxes; ++a)
      if (column[a] >= 0) weighted[a] = apply_weighting(record[a], opt.rate, kSeatAxisWeighting[a]);
    std::array<double, kSeatAxes> raw{}, w{};
    for (std::size_t k = 0; k < nseg; ++k)
      for (std::size_t i = segment_begin[k]; i < segment_begin[k + 1]; ++i) {
        for (std::size_t a = 0; a < kSeatAxes; ++a)
          if (column[a] >= 0) raw[a] = record[a][i], w[a] = weighted[a][i];
        acc[k].seat.add(raw, w);
        whole->seat.add(raw, w);
      }
  }

  // Fuel (cruise), per 100 km of the stretch.
  const bool cruising = opt.longitudinal == LongitudinalMode::cruise;
  const auto fuel_per_100km = [&](double drive_energy, double metres) {
    return metres > 0 ? fuel_litres(drive_energy, opt) * 1e5 / metres : 0.0;
  };
  // The same cruise over the smoothed profile: the drive's work per segment.
  std::vector<double> smooth_energy(nseg, 0.0);
  double smooth_total = 0;
  if (cruising) {
    const RoadProfile smooth = smoothed_profile(road, kRoughnessSmoothingWindow);
    SimulationOptions so = opt;
    so.channels = {opt.channels.front()};
    simulate_detailed(model, &smooth, so, [&](double, double x, std::span<const double>, const Workspace& ws) {
      const std::size_t k = std::min(nseg - 1, std::size_t(std::max(0.0, x - road.x0) / seg));
      smooth_energy[k] += ws.drive_power * dt;
      smooth_total += ws.drive_power * dt;
    });
  }

  const std::array<int, kSeatAxes>& seat_ch = seat;
  auto fill = [&](ImpactFigures& f, SegmentAccumulators& a) {
    const SeatSums& seat = a.seat;
    f.duration_s = double(seat.n) * dt;
    if (seat.n == 0) return;
    const long double n = (long double)seat.n;
    for (std::size_t ax = 0; ax < kSeatAxes; ++ax) {
      if (seat_ch[ax] < 0) continue;
      SeatAxisFigures s;
      s.axis = kSeatAxisName[ax];
      s.channel = model.channels[std::size_t(seat_ch[ax])].name;
      s.weighting = kSeatAxisWeighting[ax];
      s.rms = double(std::sqrt(seat.raw2[ax] / n));
      s.aw = double(std::sqrt(seat.w2[ax] / n));
      s.vdv = double(std::pow(seat.w4[ax] * dt, 0.25L));
      f.seat_axes.push_back(std::move(s));
    }
    f.aw = double(std::sqrt(seat.w2[kZ] / n));
    f.vdv = double(std::pow(seat.w4[kZ] * dt, 0.25L));
    const double awx = double(std::sqrt(seat.w2[kX] / n)), awy = double(std::sqrt(seat.w2[kY] / n));
    const double kh[3] = {1.4, 1.4, 1.0}, kc[3] = {1, 1, 1}, a3[3] = {awx, awy, f.aw};
    f.av = vibration_total_value(kh, a3);
    f.av_health = f.av;
    f.a8_av = daily_exposure_a8(f.av_health, options.exposure_s);
    f.av_comfort = vibration_total_value(kc, a3);
    const EuDirectiveCheck eu = eu_directive_check(awx, awy, f.aw, 0, 0, f.vdv, f.duration_s, options.exposure_s);
    f.a8 = eu.a8;
    f.eu_action_exceeded = eu.action_exceeded;
    f.eu_limit_exceeded = eu.limit_exceeded;
    f.comfort = comfort_label(f.av_comfort);
    f.min_tire_load = 1e300;
    for (std::size_t i = 0; i < model.tires.size(); ++i) {
      const TireLoadResult l = a.loads[i].result();
      const RoadDamageResult d = a.damage[i].result();
      if (l.dlc >= f.dlc) f.dlc = l.dlc, f.worst_tire = model.tire_names[i];
      f.lift_off_share = std::max(f.lift_off_share, l.liftoff_share);
      f.min_tire_load = std::min(f.min_tire_load, l.min_load_N);
      f.road_damage_factor = std::max(f.road_damage_factor, d.damage_factor);
    }
    f.energy_per_km = a.energy.result(opt.speed).energy_per_km_J;
    // The wear indicators: energy_per_km shared out as the heat was.
    const double heat = a.heat.dampers + a.heat.friction + a.heat.tires;
    if (heat > 0) {
      f.dampers_per_km = f.energy_per_km * a.heat.dampers / heat;
      f.friction_per_km = f.energy_per_km * a.heat.friction / heat;
      f.tires_per_km = f.energy_per_km * a.heat.tires / heat;
    }
    if (cruising) f.fuel_l_per_100km = fuel_per_100km(a.drive_energy, f.end_m - f.start_m);
  };

  // Road IRI per segment: one continuous golden-car run per track (ASTM E1926 intervals).
  std::vector<std::vector<IriSegment>> track_iri;
  for (std::size_t tr = 0; tr < road.tracks.size(); ++tr) track_iri.push_back(iri_segments(road, int(tr), seg));
  const std::vector<IriSegment> two_track_hri = road.tracks.size() == 2 ? hri_segments(road, seg) : std::vector<IriSegment>{};

  for (std::size_t k = 0; k < nseg; ++k) {
    ImpactFigures f;
    f.start_m = road.x0 + double(k) * seg;
    f.end_m = road.x0 + std::min(length, double(k + 1) * seg);
    fill(f, acc[k]);
    if (f.duration_s <= 0) continue;
    for (std::size_t tr = 0; tr < road.tracks.size(); ++tr)
      f.iri.push_back(k < track_iri[tr].size() ? track_iri[tr][k].iri : 0.0);
    if (k < two_track_hri.size()) f.hri = two_track_hri[k].iri;
    if (cruising) {
      f.fuel_smooth_l_per_100km = fuel_per_100km(smooth_energy[k], f.end_m - f.start_m);
      f.fuel_roughness_l_per_100km = f.fuel_l_per_100km - f.fuel_smooth_l_per_100km;
    }
    report.segments.push_back(std::move(f));
  }
  report.total.start_m = road.x0;
  report.total.end_m = road.x0 + length;
  fill(report.total, *whole);
  if (cruising) {
    report.total.fuel_smooth_l_per_100km = fuel_per_100km(smooth_total, length);
    report.total.fuel_roughness_l_per_100km = report.total.fuel_l_per_100km - report.total.fuel_smooth_l_per_100km;
  }
  for (std::size_t tr = 0; tr < road.tracks.size(); ++tr) report.total.iri.push_back(iri(road, int(tr)));
  if (road.tracks.size() == 2) report.total.hri = hri(road);
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const TireLoadResult l = whole->loads[i].result();
    report.tire_dlc.push_back(l.dlc);
    report.tire_lift_off_share.push_back(l.liftoff_share);
    report.tire_damage_factor.push_back(whole->damage[i].result().damage_factor);
  }
  // Equivalent ranges at one cycle per second of the run.
  const double n_eq = std::max(1.0, report.total.duration_s);
  const auto fatigue_of = [&](FatigueAccumulator& a, const std::string& name, const char* kind) {
    FatigueResult r = a.result();
    r.n_equivalent = n_eq;
    r.equivalent_range = std::pow(r.pseudo_damage / n_eq, 1.0 / options.sn_exponent);
    report.fatigue.push_back({name, kind, r});
  };
  for (std::size_t i = 0; i < model.tires.size(); ++i) fatigue_of(tire_fatigue[i], model.tire_names[i], "tire");
  for (std::size_t e = 0; e < model.elements.size(); ++e)
    fatigue_of(element_fatigue[e], model.element_names[e], "element");
  check_report_finite(report);
  return report;
}

}  // namespace roughride
