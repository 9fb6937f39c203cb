#include "roughride/study/impact.hpp"
#include "roughride/road/smoothing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <thread>

#include "roughride/assess/energy.hpp"
#include "roughride/assess/road_damage.hpp"
#include "roughride/assess/tire_loads.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/spectral.hpp"
#include "block_pipeline.hpp"
#include "impact_distributions.hpp"
#include "impact_shocks.hpp"
#include "roughride/parallel.hpp"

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
// (ISO 2631-1: Wd for x and y, Wk for z, We for rotations).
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
  void merge(const SeatSums& later) {
    for (std::size_t a = 0; a < kSeatAxes; ++a) {
      raw2[a] += later.raw2[a];
      w2[a] += later.w2[a];
      w4[a] += later.w4[a];
    }
    n += later.n;
  }
};

// Per-segment accumulators (streaming), or a piece of a segment's: the
// pieces of a segment cut by a parallel run merge in road order.
struct SegmentAccumulators {
  std::vector<TireLoadAccumulator> loads;
  std::vector<RoadDamageAccumulator> damage;
  DissipationAccumulator energy;
  SeatSums seat;
  std::size_t samples = 0;  // output samples in the segment
  double drive_energy = 0;  // J, cruise: the drive's work (sampled sum)
  DissipationSplit heat;    // J/s summed over samples: the split of `energy` by where it goes
  detail::ShockSums shocks; // ImpactOptions::shocks
  SegmentAccumulators(const Eigen::VectorXd& static_loads, double dt, double exponent) : energy(dt) {
    RoadDamageOptions ro;
    ro.exponent = exponent;
    for (double s : static_loads) {
      loads.emplace_back(s, dt);
      damage.emplace_back(s, ro);
    }
  }
  void merge(const SegmentAccumulators& later) {
    for (std::size_t i = 0; i < loads.size(); ++i) {
      loads[i].merge(later.loads[i]);
      damage[i].merge(later.damage[i]);
    }
    energy.merge(later.energy);
    seat.merge(later.seat);
    samples += later.samples;
    drive_energy += later.drive_energy;
    heat.dampers += later.heat.dampers;
    heat.friction += later.heat.friction;
    heat.tires += later.heat.tires;
    shocks.merge(later.shocks);
  }
};

// A piece of the run: the output samples [first, end) of the whole run
// (global indices), simulated from sample `lead_from` on so that the start's
// transient has died out by `first`. A run that is not cut is one piece.
struct Piece {
  std::size_t lead_from = 0, first = 0, end = 0;
  double lead_in_s = 0;  // s, the lead-in's planned length
};

// What one piece accumulates: its segments' (from first_segment on, in road
// order) and the whole-run fatigue counts of its samples.
struct PieceAccumulators {
  std::size_t first_segment = 0;
  std::vector<SegmentAccumulators> segments;
  std::vector<FatigueAccumulator> tire_fatigue, element_fatigue;
  std::optional<detail::DistributionAccumulators> distributions;  // ImpactOptions::distributions
  std::optional<FeaturePeakAccumulator> features;                   // ImpactOptions::features
};

// How many decay times of the slowest motion a lead-in lasts (e^-27.6 =
// 1e-12), and the least piece length in lead-ins (a lead-in costs at most
// 10 % more simulation).
constexpr double kLeadInDecays = 27.6;
constexpr double kPieceLeadIns = 10;
// The seat weightings' slowest decay: the 0.4 Hz second-order Butterworth
// band limit of Wk, Wd and We (ISO 2631-1 Table A.2), ω/√2 (1/s).
const double kWeightingDecayRate = 2 * M_PI * 0.4 / std::sqrt(2.0);

// The lead-in after which a run's start is forgotten (s): kLeadInDecays
// decay times of the slowest of the vehicle's modes and the seat
// weighting's; 0 for a vehicle with a mode that does not decay.
double lead_in_time(const Model& model, double speed) {
  const double decay = std::min(slowest_decay_rate(model, speed), kWeightingDecayRate);  // 1/s
  return decay > 0 ? kLeadInDecays / decay : 0.0;
}

// The pieces of a run (ImpactOptions::piece_length), as output sample
// ranges of the whole run: fixed by the road, model, speed and rate.
std::vector<Piece> plan_pieces(const Model& model, const SimulationOptions& opt, const ImpactOptions& options,
                               double length, double total_time) {
  // As simulate() counts a run's samples.
  const std::size_t samples = std::size_t(std::floor(total_time * opt.rate + 1e-9)) + 1;
  const std::vector<Piece> whole = {{0, 0, samples}};
  if (!(options.piece_length > 0) || opt.longitudinal != LongitudinalMode::constant || opt.duration > 0 || opt.rig ||
      !opt.forces.empty())
    return whole;
  const double lead_time = lead_in_time(model, opt.speed);  // s
  if (!(lead_time > 0)) return whole;
  const double piece_m = std::max(options.piece_length, kPieceLeadIns * lead_time * opt.speed);
  const std::size_t count = std::size_t(std::floor(length / piece_m));
  if (count < 2) return whole;
  const std::size_t lead = std::size_t(std::ceil(lead_time * opt.rate));
  std::vector<Piece> pieces(count);
  for (std::size_t c = 1; c < count; ++c) {
    const std::size_t first = std::size_t(std::ceil(double(c) * piece_m / opt.speed * opt.rate));
    pieces[c] = {first > lead ? first - lead : 0, first, 0, lead_time};
  }
  for (std::size_t c = 0; c < count; ++c) pieces[c].end = c + 1 < count ? pieces[c + 1].first : samples;
  return pieces;
}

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
  ShockExposure shock_life = options.shock_life;
  shock_life.daily_exposure_s = options.exposure_s;
  if (options.shocks) {
    validate_shock_exposure(shock_life);
    report.shock_life = shock_life;
    if (opt.rate < SpinalResponse2018::kMinRate)
      throw InputError("", 0, "--rate",
                       fmt::format("ISO 2631-5:2018 needs at least {:g} samples per second; the run's rate is {:g} Hz",
                                   SpinalResponse2018::kMinRate, opt.rate));
  }
  if (!(options.sn_exponent > 0) || !std::isfinite(options.sn_exponent))
    throw InputError("", 0, "--sn-exponent", "the S-N exponent must be a positive number");
  FatigueOptions fatigue_options;
  fatigue_options.curve.m = options.sn_exponent;
  std::vector<std::size_t> axes;  // the seat axes the model has
  for (std::size_t ax = 0; ax < kSeatAxes; ++ax)
    if (column[ax] >= 0) axes.push_back(ax);

  const bool constant_speed = opt.longitudinal == LongitudinalMode::constant && !opt.rig;
  const std::vector<Piece> pieces = plan_pieces(model, opt, options, length, total_time);
  const std::size_t samples_total = pieces.back().end;
  report.pieces = pieces.size();
  report.lead_in_s = pieces.back().lead_in_s;
  // The loads the run starts from (the first piece's start): every piece
  // judges its tyres against them.
  // One contact for every piece: a `surface` tyre's line and an enveloping
  // tyre's effective road are passes over the whole road, made once.
  const RoadContact contact = opt.rig ? make_rig_contact(model, road) : make_road_contact(model, &road);
  const Eigen::VectorXd static_loads = initial_static_state(model, contact, opt).tire_load;
  // The seat record per axis (FFT weighting only). A run in pieces fills
  // each piece's samples in place; one run (of a length known only at its
  // end, when the speed varies) appends.
  std::array<std::vector<double>, kSeatAxes> record;
  // The Welch segment of the seat spectra: one length for every piece.
  std::size_t shortest_piece = samples_total;
  for (const Piece& p : pieces) shortest_piece = std::min(shortest_piece, p.end - p.first);
  const std::size_t psd_segment = detail::seat_psd_segment(shortest_piece, opt.rate);
  if (!stream && pieces.size() > 1)
    for (std::size_t ax : axes) record[ax].assign(samples_total, 0.0);

  // Progress: the samples done over all pieces, told from the caller's thread.
  std::atomic<std::size_t> samples_done{0};
  const std::size_t samples_to_do = [&] {
    std::size_t n = 0;
    for (const Piece& p : pieces) n += p.end - p.lead_from;
    return n;
  }();
  const std::thread::id caller = std::this_thread::get_id();
  double next_progress = 0.1;
  const auto tell_progress = [&](std::size_t done_here) {
    const std::size_t done = samples_done.fetch_add(done_here) + done_here;
    if (!options.progress || std::this_thread::get_id() != caller) return;
    const double share = std::min(1.0, double(done) / double(samples_to_do));
    if (share >= next_progress) {
      options.progress(share);
      next_progress = share + 0.01;
    }
  };

  // One piece: its simulation from its lead-in, and the accumulations of
  // the samples it owns. Each record holds what the assessments read: x,
  // the seat channels, the heat split, the drive power, the tyre loads and
  // the element forces. Within a piece they are consumed in order — on a
  // second thread when the run is one piece and there are threads to spare,
  // so the figures are the same whatever the thread count.
  const std::size_t nt = model.tires.size(), ne = model.elements.size();
  const std::size_t stride = 1 + kSeatAxes + 4 + nt + ne;
  const std::vector<FeatureWindow> feature_list =
      opt.rig ? std::vector<FeatureWindow>{} : feature_windows(model, options.features, opt.speed);
  const auto run_piece = [&](const Piece& piece, PieceAccumulators& out, int pipeline_workers) {
    std::array<WeightingFilter, kSeatAxes> filter = {
        WeightingFilter(kSeatAxisWeighting[0], opt.rate), WeightingFilter(kSeatAxisWeighting[1], opt.rate),
        WeightingFilter(kSeatAxisWeighting[2], opt.rate), WeightingFilter(kSeatAxisWeighting[3], opt.rate),
        WeightingFilter(kSeatAxisWeighting[4], opt.rate)};
    out.tire_fatigue.assign(nt, FatigueAccumulator(fatigue_options));
    out.element_fatigue.assign(ne, FatigueAccumulator(fatigue_options));
    if (!feature_list.empty()) out.features.emplace(feature_list, 1 + nt);
    if (options.distributions)
      out.distributions.emplace(axes.size(), opt.rate, psd_segment,
                                std::span<const double>(static_loads.data(), std::size_t(static_loads.size())));
    // ISO 2631-5 while streaming (no record held): from the lead-in on.
    std::optional<detail::ShockStream> shock_stream;
    if (options.shocks && stream) shock_stream.emplace(opt.rate, double(piece.lead_from) / opt.rate);
    std::size_t sample = piece.lead_from;  // global index of the next record
    std::vector<double> feature_sample(1 + nt);
    SegmentAccumulators* current = nullptr;
    std::size_t current_segment = 0;
    const auto consume = [&](const double* rec) {
      const std::size_t i = sample++;
      const double* raw_in = rec + 1;
      std::array<double, kSeatAxes> raw{}, weighted{};
      for (std::size_t ax : axes) raw[ax] = raw_in[ax];
      // The lead-in's samples only bring the weighting filters to the run's
      // state; they belong to the piece before.
      if (stream)
        for (std::size_t ax : axes) weighted[ax] = filter[ax].process(raw[ax]);
      const detail::ShockPeaks shock_peaks = shock_stream ? shock_stream->add(raw[kX], raw[kY], raw[kZ]) : detail::ShockPeaks{};
      if (i < piece.first) return;
      // At constant speed the position of sample i is the run's x0 + v·t_i,
      // the same bits in every piece; otherwise the run's own distance.
      const double x = constant_speed ? road.x0 + opt.speed * std::min(double(i) / opt.rate, total_time) : rec[0];
      const std::size_t k = std::min(nseg - 1, std::size_t(std::max(0.0, x - road.x0) / seg));
      if (!current || k != current_segment) {
        if (out.segments.empty()) out.first_segment = k;
        while (out.first_segment + out.segments.size() <= k)
          out.segments.emplace_back(static_loads, dt, options.damage_exponent);
        current = &out.segments[k - out.first_segment];
        current_segment = k;
      }
      SegmentAccumulators& acc = *current;
      ++acc.samples;
      if (stream) {
        acc.seat.add(raw, weighted);
        if (shock_stream) acc.shocks.add(shock_peaks, raw[kZ]);
      } else if (pieces.size() > 1)
        for (std::size_t ax : axes) record[ax][i] = raw[ax];
      else
        for (std::size_t ax : axes) record[ax].push_back(raw[ax]);
      const double* heat = rec + 1 + kSeatAxes;  // dampers, friction, tires, drive power
      const double* loads = heat + 4;
      const double* forces = loads + nt;
      acc.heat.dampers += heat[0];
      acc.heat.friction += heat[1];
      acc.heat.tires += heat[2];
      acc.energy.add_power(heat[0] + heat[1] + heat[2]);
      acc.drive_energy += heat[3] * dt;
      for (std::size_t e = 0; e < ne; ++e) out.element_fatigue[e].add(forces[e]);
      for (std::size_t t = 0; t < nt; ++t) {
        out.tire_fatigue[t].add(loads[t]);
        acc.loads[t].add(loads[t]);
        acc.damage[t].add(loads[t]);
      }
      if (out.features) {
        feature_sample[0] = raw[kZ];
        std::copy(loads, loads + nt, feature_sample.begin() + 1);
        out.features->add(double(i) / opt.rate, x, feature_sample);
      }
      if (out.distributions) {
        std::array<double, kSeatAxes> seat_now{};
        for (std::size_t a = 0; a < axes.size(); ++a) seat_now[a] = raw[axes[a]];
        out.distributions->add(std::span<const double>(seat_now.data(), axes.size()),
                               std::span<const double>(loads, nt));
      }
    };
    detail::BlockPipeline pipeline(stride, pipeline_workers, [&](const double* rec, std::size_t n) {
      for (std::size_t r = 0; r < n; ++r) consume(rec + r * stride);
      tell_progress(n);
    });
    SimulationOptions po = opt;
    if (pieces.size() > 1) {
      // Start at the lead-in on the whole run's output grid, end on its
      // last owned sample.
      po.start_distance = opt.speed * (double(piece.lead_from) / opt.rate);
      po.duration = double(piece.end - 1 - piece.lead_from) / opt.rate;
    }
    simulate_detailed(model, contact, po, [&](double, double x, std::span<const double> v, const Workspace& ws) {
      double* rec = pipeline.next();
      rec[0] = x;
      for (std::size_t ax = 0; ax < kSeatAxes; ++ax) rec[1 + ax] = column[ax] >= 0 ? v[std::size_t(column[ax])] : 0.0;
      const DissipationSplit split = dissipated_power_split(model, ws);
      double* heat = rec + 1 + kSeatAxes;
      heat[0] = split.dampers;
      heat[1] = split.friction;
      heat[2] = split.tires;
      heat[3] = ws.drive_power;
      double* loads = heat + 4;
      double* forces = loads + nt;
      for (std::size_t t = 0; t < nt; ++t) loads[t] = ws.tire_load[Eigen::Index(t)];
      for (std::size_t e = 0; e < ne; ++e) forces[e] = ws.element_force[Eigen::Index(e)];
    });
    pipeline.finish();
    if (shock_stream && current && piece.end == samples_total) current->shocks.add(shock_stream->finish(), 0.0);
    if (pieces.size() > 1 && sample != piece.end)
      throw NumericalError(fmt::format("piece of the run from sample {} gave {} samples, not {}", piece.first,
                                       sample - piece.lead_from, piece.end - piece.lead_from));
  };

  std::vector<PieceAccumulators> piece_acc(pieces.size());
  if (pieces.size() == 1) {
    const bool second_thread = options.jobs > 1 || (options.jobs == 0 && std::thread::hardware_concurrency() > 1);
    run_piece(pieces.front(), piece_acc.front(), second_thread ? 1 : 0);
  } else {
    const auto errors = detail::parallel_for(pieces.size(), detail::worker_count(pieces.size(), options.jobs),
                                             [&](std::size_t p) { run_piece(pieces[p], piece_acc[p], 0); });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  // The pieces joined in road order: each segment's parts, the whole run's
  // segments, the fatigue counts.
  std::vector<SegmentAccumulators> acc;
  for (PieceAccumulators& p : piece_acc)
    for (std::size_t j = 0; j < p.segments.size(); ++j) {
      const std::size_t k = p.first_segment + j;
      while (acc.size() <= k) acc.emplace_back(static_loads, dt, options.damage_exponent);
      acc[k].merge(p.segments[j]);
    }
  while (acc.size() < nseg) acc.emplace_back(static_loads, dt, options.damage_exponent);
  std::vector<FatigueAccumulator> tire_fatigue = std::move(piece_acc.front().tire_fatigue);
  std::vector<FatigueAccumulator> element_fatigue = std::move(piece_acc.front().element_fatigue);
  for (std::size_t p = 1; p < piece_acc.size(); ++p) {
    for (std::size_t t = 0; t < nt; ++t) tire_fatigue[t].merge(piece_acc[p].tire_fatigue[t]);
    for (std::size_t e = 0; e < ne; ++e) element_fatigue[e].merge(piece_acc[p].element_fatigue[e]);
  }
  std::optional<detail::DistributionAccumulators> distributions = std::move(piece_acc.front().distributions);
  std::optional<FeaturePeakAccumulator> features = std::move(piece_acc.front().features);
  for (std::size_t p = 1; p < piece_acc.size() && features; ++p) features->merge(*piece_acc[p].features);
  for (std::size_t p = 1; p < piece_acc.size() && distributions; ++p) distributions->merge(*piece_acc[p].distributions);
  piece_acc.clear();

  if (!stream) {
    // Weight the whole record once, then add each sample to its segment
    // (the segments' samples are consecutive: the vehicle only goes forward).
    std::array<std::vector<double>, kSeatAxes> weighted;
    for (std::size_t ax : axes) weighted[ax] = apply_weighting(record[ax], opt.rate, kSeatAxisWeighting[ax]);
    std::array<double, kSeatAxes> raw{}, w{};
    std::optional<detail::ShockStream> shock_stream;
    if (options.shocks) shock_stream.emplace(opt.rate, 0.0);
    std::size_t i = 0, last = 0;
    for (std::size_t k = 0; k < nseg; ++k)
      for (std::size_t end = i + acc[k].samples; i < end; ++i) {
        for (std::size_t ax : axes) raw[ax] = record[ax][i], w[ax] = weighted[ax][i];
        acc[k].seat.add(raw, w);
        if (shock_stream) acc[k].shocks.add(shock_stream->add(raw[kX], raw[kY], raw[kZ]), raw[kZ]);
        last = k;
      }
    if (shock_stream) acc[last].shocks.add(shock_stream->finish(), 0.0);
  }
  SegmentAccumulators whole(static_loads, dt, options.damage_exponent);
  for (const SegmentAccumulators& a : acc) whole.merge(a);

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
    if (options.shocks)
      f.shocks = detail::impact_shocks(a.shocks, f.duration_s, opt.rate, seat_ch[kX] >= 0, seat_ch[kY] >= 0, shock_life);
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
  fill(report.total, whole);
  if (cruising) {
    report.total.fuel_smooth_l_per_100km = fuel_per_100km(smooth_total, length);
    report.total.fuel_roughness_l_per_100km = report.total.fuel_l_per_100km - report.total.fuel_smooth_l_per_100km;
  }
  for (std::size_t tr = 0; tr < road.tracks.size(); ++tr) report.total.iri.push_back(iri(road, int(tr)));
  if (road.tracks.size() == 2) report.total.hri = hri(road);
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const TireLoadResult l = whole.loads[i].result();
    report.tire_dlc.push_back(l.dlc);
    report.tire_lift_off_share.push_back(l.liftoff_share);
    report.tire_damage_factor.push_back(whole.damage[i].result().damage_factor);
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
  if (features)
    for (const FeaturePeaks& p : features->peaks()) {
      ImpactFeature f;
      f.peaks = p;
      if (p.samples > 0) {
        f.seat_az_max = p.max[0];
        f.seat_az_min = p.min[0];
        f.tire_load_min = std::numeric_limits<double>::infinity();
        f.tire_load_max = -std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < nt; ++t) {
          if (p.min[1 + t] < f.tire_load_min) f.tire_load_min = p.min[1 + t], f.tire_min = model.tire_names[t];
          if (p.max[1 + t] > f.tire_load_max) f.tire_load_max = p.max[1 + t], f.tire_max = model.tire_names[t];
        }
      }
      report.features.push_back(std::move(f));
    }
  if (distributions) {
    ImpactDistributions d;
    std::vector<detail::SeatAxisInfo> info;
    for (std::size_t ax : axes)
      info.push_back({kSeatAxisName[ax], model.channels[std::size_t(seat[ax])].name, kSeatAxisWeighting[ax]});
    detail::finish_distributions(d, *distributions, info, model, road);
    // The worst segment for the rider: the highest seat a_w.
    std::size_t worst = 0;
    for (std::size_t k = 1; k < report.segments.size(); ++k)
      if (report.segments[k].aw > report.segments[worst].aw) worst = k;
    if (!report.segments.empty()) {
      const ImpactFigures& w = report.segments[worst];
      std::size_t tire = 0;
      for (std::size_t i = 0; i < model.tire_names.size(); ++i)
        if (model.tire_names[i] == w.worst_tire) tire = i;
      // The pieces' lead-in where the run was cut (one linearisation, not two).
      const double lead = report.pieces > 1 ? report.lead_in_s : lead_in_time(model, opt.speed);
      detail::worst_segment_excerpt(d, model, contact, road, opt, w.start_m, w.end_m, lead, seat[kZ], tire);
      if (!d.excerpt_t.empty()) d.worst_segment = int(worst);
    }
    report.distributions = std::move(d);
  }
  return report;
}

}  // namespace roughride
