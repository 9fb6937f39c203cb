// The road-impact report (study/impact.hpp): one run (or its parallel
// pieces) of the vehicle over the road, every output sample consumed in
// road order by the assessments of its segment — seat vibration, tyre
// loads, road damage, energy, fatigue, ISO 2631-5, features, distributions.
// The parts (seat axes, per-sample record, accumulators, pieces, figures)
// are in impact_parts.hpp; this file runs them.
#include "roughride/study/impact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

#include "block_pipeline.hpp"
#include "impact_distributions.hpp"
#include "impact_parts.hpp"
#include "impact_shocks.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/warnings.hpp"
#include "roughride/parallel.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/smoothing.hpp"
#include "roughride/solve/forces.hpp"

namespace roughride {
namespace {

using namespace detail;

// One impact run: its set-up (seat channels, segments, pieces, contact,
// static loads), the pieces' runs, their joining, and the report.
class ImpactRun {
 public:
  ImpactRun(const Model& model, const RoadProfile& road, const SimulationOptions& simulation,
            const ImpactOptions& options);
  ImpactReport report();

 private:
  class PieceConsumer;
  void choose_seat_channels();
  void check_options();
  void tell_progress(std::size_t done_here);
  void run_piece(const Piece& piece, PieceAccumulators& out, int pipeline_workers);
  std::vector<SegmentAccumulators> join_pieces(std::vector<PieceAccumulators>& piece_acc);
  void weight_seat_record(std::vector<SegmentAccumulators>& acc) const;
  void smooth_cruise(std::vector<double>& segment_energy, double& total_energy) const;
  void add_segments(const std::vector<SegmentAccumulators>& acc, const std::vector<double>& smooth_energy);
  void add_total(const SegmentAccumulators& whole, double smooth_total);
  void add_fatigue(std::vector<FatigueAccumulator>& tire_fatigue, std::vector<FatigueAccumulator>& element_fatigue);
  void add_features(const FeaturePeakAccumulator& features);
  void add_distributions(const DistributionAccumulators& distributions);
  std::size_t segment_of(double x) const {
    return std::min(nseg_ - 1, std::size_t(std::max(0.0, x - road_.x0) / seg_));
  }
  FigureContext figure_context() const {
    return {model_, opt_, options_, seat_, shock_life_, dt_, opt_.longitudinal == LongitudinalMode::cruise};
  }

  const Model& model_;
  const RoadProfile& road_;
  const ImpactOptions& options_;
  SimulationOptions opt_;  // the caller's, reporting the seat channels
  ImpactReport report_;
  std::array<int, kSeatAxes> seat_{};    // channel per axis, −1 = none
  std::array<int, kSeatAxes> column_{};  // column of each axis in the sample, −1 = none
  std::vector<std::size_t> axes_;        // the seat axes the model has
  double dt_ = 0, length_ = 0, seg_ = 0, total_time_ = 0;  // s, m, m, s
  std::size_t nseg_ = 1;
  // Seat weighting: the exact FFT realisation over the whole record (held in
  // memory, ~60 bytes per sample) for runs up to an hour; beyond that, at
  // rates of 1 kHz and more, the causal IIR realisation streams sample by
  // sample (no record held; within 0.8 % of the analog weighting at 1 kHz).
  bool stream_ = false;
  bool constant_speed_ = false;
  ShockExposure shock_life_;
  FatigueOptions fatigue_options_;
  std::vector<Piece> pieces_;
  std::size_t samples_total_ = 0, psd_segment_ = 0;
  // One contact for every piece: a `surface` tyre's line and an enveloping
  // tyre's effective road are passes over the whole road, made once.
  RoadContact contact_;
  Eigen::VectorXd static_loads_;  // N, the loads the run starts from: every piece judges its tyres against them
  // The seat record per axis (FFT weighting only). A run in pieces fills
  // each piece's samples in place; one run (of a length known only at its
  // end, when the speed varies) appends.
  std::array<std::vector<double>, kSeatAxes> record_;
  ImpactRow row_;
  std::vector<FeatureWindow> feature_list_;
  // Progress: the samples done over all pieces, told from the caller's thread.
  std::atomic<std::size_t> samples_done_{0};
  std::size_t samples_to_do_ = 0;
  std::thread::id caller_;
  double next_progress_ = 0.1;
};

ImpactRun::ImpactRun(const Model& model, const RoadProfile& road, const SimulationOptions& simulation,
                     const ImpactOptions& options)
    : model_(model), road_(road), options_(options), opt_(simulation),
      row_(model.tires.size(), model.elements.size()) {
  report_.model = model.name;
  report_.road = road.source;
  report_.speed = simulation.speed;
  report_.tracks = road.track_names;
  report_.tire_names = model.tire_names;
  if (model.tires.empty()) throw InputError(model.source, 0, "tires", "the impact report needs a model with tyres");
  choose_seat_channels();
  dt_ = 1.0 / opt_.rate;
  length_ = opt_.distance > 0 ? opt_.distance : road.length();
  seg_ = options.segment_length > 0 ? options.segment_length : length_;
  nseg_ = std::max<std::size_t>(1, std::size_t(std::ceil(length_ / seg_ - 1e-9)));
  total_time_ = opt_.duration > 0 ? opt_.duration : length_ / opt_.speed;
  stream_ = options.seat_weighting == ImpactOptions::SeatWeighting::streaming ||
            (options.seat_weighting == ImpactOptions::SeatWeighting::automatic && opt_.rate >= 1000.0 &&
             total_time_ > 3600.0);
  check_options();
  constant_speed_ = opt_.longitudinal == LongitudinalMode::constant && !opt_.rig;
  pieces_ = plan_pieces(model, opt_, options, length_, total_time_);
  samples_total_ = pieces_.back().end;
  report_.pieces = pieces_.size();
  report_.lead_in_s = pieces_.back().lead_in_s;
  contact_ = opt_.rig ? make_rig_contact(model, road) : make_road_contact(model, &road);
  static_loads_ = initial_static_state(model, contact_, opt_).tire_load;
  // The Welch segment of the seat spectra: one length for every piece.
  std::size_t shortest_piece = samples_total_;
  for (const Piece& p : pieces_) shortest_piece = std::min(shortest_piece, p.end - p.first);
  psd_segment_ = seat_psd_segment(shortest_piece, opt_.rate);
  if (!stream_ && pieces_.size() > 1)
    for (std::size_t ax : axes_) record_[ax].assign(samples_total_, 0.0);
  feature_list_ = opt_.rig ? std::vector<FeatureWindow>{} : feature_windows(model, options.features, opt_.speed);
  for (const Piece& p : pieces_) samples_to_do_ += p.end - p.lead_from;
  caller_ = std::this_thread::get_id();
}

void ImpactRun::choose_seat_channels() {
  const std::string* requested[kSeatAxes] = {&options_.seat_x, &options_.seat_y, &options_.seat_z,
                                              &options_.seat_roll, &options_.seat_pitch};
  for (std::size_t a = 0; a < kSeatAxes; ++a) seat_[a] = seat_axis_channel(model_, *requested[a], a);
  if (seat_[kZ] < 0)
    throw InputError(model_.source, 0, "channels",
                     "no vertical acceleration channel to judge as the seat; name one with --seat-z");
  report_.seat_channel = model_.channels[std::size_t(seat_[kZ])].name;
  // The simulation reports the seat channels in the order z, x, y, roll,
  // pitch (z first, as before the rotations were added).
  opt_.channels.clear();
  column_.fill(-1);
  for (std::size_t a : {kZ, kX, kY, kRoll, kPitch})
    if (seat_[a] >= 0) {
      column_[a] = int(opt_.channels.size());
      opt_.channels.push_back(seat_[a]);
    }
  for (std::size_t ax = 0; ax < kSeatAxes; ++ax)
    if (column_[ax] >= 0) axes_.push_back(ax);
}

void ImpactRun::check_options() {
  shock_life_ = options_.shock_life;
  shock_life_.daily_exposure_s = options_.exposure_s;
  if (options_.shocks) {
    validate_shock_exposure(shock_life_);
    report_.shock_life = shock_life_;
    if (opt_.rate < SpinalResponse2018::kMinRate)
      throw InputError("", 0, "--rate",
                       fmt::format("ISO 2631-5:2018 needs at least {:g} samples per second; the run's rate is {:g} Hz",
                                   SpinalResponse2018::kMinRate, opt_.rate));
  }
  if (!(options_.sn_exponent > 0) || !std::isfinite(options_.sn_exponent))
    throw InputError("", 0, "--sn-exponent", "the S-N exponent must be a positive number");
  fatigue_options_.curve.m = options_.sn_exponent;
}

void ImpactRun::tell_progress(std::size_t done_here) {
  const std::size_t done = samples_done_.fetch_add(done_here) + done_here;
  if (!options_.progress || std::this_thread::get_id() != caller_) return;
  const double share = std::min(1.0, double(done) / double(samples_to_do_));
  if (share >= next_progress_) {
    options_.progress(share);
    next_progress_ = share + 0.01;
  }
}

// The assessments of one piece, fed its records in order: its lead-in's
// samples only bring the weighting filters and the spinal models to the
// run's state; the samples it owns go to their segments.
class ImpactRun::PieceConsumer {
 public:
  PieceConsumer(ImpactRun& run, const Piece& piece, PieceAccumulators& out)
      : run_(run), piece_(piece), out_(out), sample_(piece.lead_from), feature_sample_(1 + run.model_.tires.size()),
        filter_{WeightingFilter(kSeatAxisWeighting[0], run.opt_.rate), WeightingFilter(kSeatAxisWeighting[1], run.opt_.rate),
                WeightingFilter(kSeatAxisWeighting[2], run.opt_.rate), WeightingFilter(kSeatAxisWeighting[3], run.opt_.rate),
                WeightingFilter(kSeatAxisWeighting[4], run.opt_.rate)} {
    const std::size_t nt = run.model_.tires.size(), ne = run.model_.elements.size();
    out.tire_fatigue.assign(nt, FatigueAccumulator(run.fatigue_options_));
    out.element_fatigue.assign(ne, FatigueAccumulator(run.fatigue_options_));
    if (!run.feature_list_.empty()) out.features.emplace(run.feature_list_, 1 + nt);
    if (run.options_.distributions)
      out.distributions.emplace(run.axes_.size(), run.opt_.rate, run.psd_segment_,
                                std::span<const double>(run.static_loads_.data(), std::size_t(run.static_loads_.size())));
    // ISO 2631-5 while streaming (no record held): from the lead-in on.
    if (run.options_.shocks && run.stream_) shock_stream_.emplace(run.opt_.rate, double(piece.lead_from) / run.opt_.rate);
  }

  void consume(const double* row);
  // After the last record: the open half-waves at the run's end, and the
  // check that the piece gave the samples it was planned to.
  void finish();

 private:
  SegmentAccumulators& segment(std::size_t k) {
    if (!current_ || k != current_segment_) {
      if (out_.segments.empty()) out_.first_segment = k;
      while (out_.first_segment + out_.segments.size() <= k)
        out_.segments.emplace_back(run_.static_loads_, run_.dt_, run_.options_.damage_exponent);
      current_ = &out_.segments[k - out_.first_segment];
      current_segment_ = k;
    }
    return *current_;
  }

  ImpactRun& run_;
  const Piece& piece_;
  PieceAccumulators& out_;
  std::size_t sample_;  // global index of the next record
  std::vector<double> feature_sample_;
  std::array<WeightingFilter, kSeatAxes> filter_;
  std::optional<ShockStream> shock_stream_;
  SegmentAccumulators* current_ = nullptr;
  std::size_t current_segment_ = 0;
};

void ImpactRun::PieceConsumer::consume(const double* row) {
  const ImpactRun& r = run_;
  const std::size_t i = sample_++;
  const SeatValues seat = ImpactRow::seat(row);
  SeatValues raw{}, weighted{};
  for (std::size_t ax : r.axes_) raw[ax] = seat[ax];
  if (r.stream_)
    for (std::size_t ax : r.axes_) weighted[ax] = filter_[ax].process(raw[ax]);
  const ShockPeaks shock_peaks = shock_stream_ ? shock_stream_->add(raw[kX], raw[kY], raw[kZ]) : ShockPeaks{};
  if (i < piece_.first) return;
  // At constant speed the position of sample i is the run's x0 + v·t_i,
  // the same bits in every piece; otherwise the run's own distance.
  const double x = r.constant_speed_ ? r.road_.x0 + r.opt_.speed * std::min(double(i) / r.opt_.rate, r.total_time_)
                                     : ImpactRow::x(row);
  SegmentAccumulators& acc = segment(r.segment_of(x));
  ++acc.samples;
  if (r.stream_) {
    acc.seat.add(raw, weighted);
    if (shock_stream_) acc.shocks.add(shock_peaks, raw[kZ]);
  } else if (r.pieces_.size() > 1) {
    for (std::size_t ax : r.axes_) run_.record_[ax][i] = raw[ax];
  } else {
    for (std::size_t ax : r.axes_) run_.record_[ax].push_back(raw[ax]);
  }
  const DissipationSplit heat = ImpactRow::heat(row);
  acc.heat.dampers += heat.dampers;
  acc.heat.friction += heat.friction;
  acc.heat.tires += heat.tires;
  acc.energy.add_power(heat.dampers + heat.friction + heat.tires);
  acc.drive_energy += ImpactRow::drive_power(row) * r.dt_;
  const std::span<const double> loads = r.row_.tire_loads(row), forces = r.row_.element_forces(row);
  for (std::size_t e = 0; e < forces.size(); ++e) out_.element_fatigue[e].add(forces[e]);
  for (std::size_t t = 0; t < loads.size(); ++t) {
    out_.tire_fatigue[t].add(loads[t]);
    acc.loads[t].add(loads[t]);
    acc.damage[t].add(loads[t]);
  }
  if (out_.features) {
    feature_sample_[0] = raw[kZ];
    std::copy(loads.begin(), loads.end(), feature_sample_.begin() + 1);
    out_.features->add(double(i) / r.opt_.rate, x, feature_sample_);
  }
  if (out_.distributions) {
    SeatValues seat_now{};
    for (std::size_t a = 0; a < r.axes_.size(); ++a) seat_now[a] = raw[r.axes_[a]];
    out_.distributions->add(std::span<const double>(seat_now.data(), r.axes_.size()), loads);
  }
}

void ImpactRun::PieceConsumer::finish() {
  if (shock_stream_ && current_ && piece_.end == run_.samples_total_) current_->shocks.add(shock_stream_->finish(), 0.0);
  if (run_.pieces_.size() > 1 && sample_ != piece_.end)
    throw NumericalError(fmt::format("piece of the run from sample {} gave {} samples, not {}", piece_.first,
                                     sample_ - piece_.lead_from, piece_.end - piece_.lead_from));
}

// One piece: its simulation from its lead-in, its records consumed in
// order — on a second thread when the run is one piece and there are
// threads to spare, so the figures are the same whatever the thread count.
void ImpactRun::run_piece(const Piece& piece, PieceAccumulators& out, int pipeline_workers) {
  PieceConsumer consumer(*this, piece, out);
  const std::size_t stride = row_.stride();
  BlockPipeline pipeline(stride, pipeline_workers, [&](const double* rows, std::size_t n) {
    for (std::size_t r = 0; r < n; ++r) consumer.consume(rows + r * stride);
    tell_progress(n);
  });
  SimulationOptions po = opt_;
  if (pieces_.size() > 1) {
    // Start at the lead-in on the whole run's output grid, end on its last
    // owned sample.
    po.start_distance = opt_.speed * (double(piece.lead_from) / opt_.rate);
    po.duration = double(piece.end - 1 - piece.lead_from) / opt_.rate;
  }
  simulate_detailed(model_, contact_, po, [&](double, double x, std::span<const double> v, const Workspace& ws) {
    row_.write(pipeline.next(), model_, x, v, column_, ws);
  });
  pipeline.finish();
  consumer.finish();
}

// The pieces joined in road order: each segment's parts, the whole run's
// segments (the fatigue counts, features and distributions are left in the
// first piece's accumulators).
std::vector<SegmentAccumulators> ImpactRun::join_pieces(std::vector<PieceAccumulators>& piece_acc) {
  std::vector<SegmentAccumulators> acc;
  for (PieceAccumulators& p : piece_acc)
    for (std::size_t j = 0; j < p.segments.size(); ++j) {
      const std::size_t k = p.first_segment + j;
      while (acc.size() <= k) acc.emplace_back(static_loads_, dt_, options_.damage_exponent);
      acc[k].merge(p.segments[j]);
    }
  while (acc.size() < nseg_) acc.emplace_back(static_loads_, dt_, options_.damage_exponent);
  PieceAccumulators& first = piece_acc.front();
  for (std::size_t p = 1; p < piece_acc.size(); ++p) {
    for (std::size_t t = 0; t < first.tire_fatigue.size(); ++t) first.tire_fatigue[t].merge(piece_acc[p].tire_fatigue[t]);
    for (std::size_t e = 0; e < first.element_fatigue.size(); ++e)
      first.element_fatigue[e].merge(piece_acc[p].element_fatigue[e]);
    if (first.features) first.features->merge(*piece_acc[p].features);
    if (first.distributions) first.distributions->merge(*piece_acc[p].distributions);
  }
  return acc;
}

// The FFT weighting: the whole record weighted once, then each sample added
// to its segment (the segments' samples are consecutive: the vehicle only
// goes forward).
void ImpactRun::weight_seat_record(std::vector<SegmentAccumulators>& acc) const {
  std::array<std::vector<double>, kSeatAxes> weighted;
  for (std::size_t ax : axes_) weighted[ax] = apply_weighting(record_[ax], opt_.rate, kSeatAxisWeighting[ax]);
  SeatValues raw{}, w{};
  std::optional<ShockStream> shock_stream;
  if (options_.shocks) shock_stream.emplace(opt_.rate, 0.0);
  std::size_t i = 0, last = 0;
  for (std::size_t k = 0; k < nseg_; ++k)
    for (std::size_t end = i + acc[k].samples; i < end; ++i) {
      for (std::size_t ax : axes_) raw[ax] = record_[ax][i], w[ax] = weighted[ax][i];
      acc[k].seat.add(raw, w);
      if (shock_stream) acc[k].shocks.add(shock_stream->add(raw[kX], raw[kY], raw[kZ]), raw[kZ]);
      last = k;
    }
  if (shock_stream) acc[last].shocks.add(shock_stream->finish(), 0.0);
}

// The same cruise over the smoothed profile: the drive's work per segment
// and in total (J), the share of the fuel that is not the roughness's.
void ImpactRun::smooth_cruise(std::vector<double>& segment_energy, double& total_energy) const {
  const RoadProfile smooth = smoothed_profile(road_, kRoughnessSmoothingWindow);
  SimulationOptions so = opt_;
  so.channels = {opt_.channels.front()};
  simulate_detailed(model_, &smooth, so, [&](double, double x, std::span<const double>, const Workspace& ws) {
    segment_energy[segment_of(x)] += ws.drive_power * dt_;
    total_energy += ws.drive_power * dt_;
  });
}

void ImpactRun::add_segments(const std::vector<SegmentAccumulators>& acc, const std::vector<double>& smooth_energy) {
  const FigureContext context = figure_context();
  // Road IRI per segment: one continuous golden-car run per track (ASTM E1926 intervals).
  std::vector<std::vector<IriSegment>> track_iri;
  for (std::size_t tr = 0; tr < road_.tracks.size(); ++tr) track_iri.push_back(iri_segments(road_, int(tr), seg_));
  const std::vector<IriSegment> two_track_hri =
      road_.tracks.size() == 2 ? hri_segments(road_, seg_) : std::vector<IriSegment>{};
  for (std::size_t k = 0; k < nseg_; ++k) {
    ImpactFigures f;
    f.start_m = road_.x0 + double(k) * seg_;
    f.end_m = road_.x0 + std::min(length_, double(k + 1) * seg_);
    fill_figures(f, acc[k], context);
    if (f.duration_s <= 0) continue;
    for (std::size_t tr = 0; tr < road_.tracks.size(); ++tr)
      f.iri.push_back(k < track_iri[tr].size() ? track_iri[tr][k].iri : 0.0);
    if (k < two_track_hri.size()) f.hri = two_track_hri[k].iri;
    if (context.cruising) {
      f.fuel_smooth_l_per_100km = fuel_per_100km(smooth_energy[k], f.end_m - f.start_m, opt_);
      f.fuel_roughness_l_per_100km = f.fuel_l_per_100km - f.fuel_smooth_l_per_100km;
    }
    report_.segments.push_back(std::move(f));
  }
}

void ImpactRun::add_total(const SegmentAccumulators& whole, double smooth_total) {
  const FigureContext context = figure_context();
  ImpactFigures& total = report_.total;
  total.start_m = road_.x0;
  total.end_m = road_.x0 + length_;
  fill_figures(total, whole, context);
  if (context.cruising) {
    total.fuel_smooth_l_per_100km = fuel_per_100km(smooth_total, length_, opt_);
    total.fuel_roughness_l_per_100km = total.fuel_l_per_100km - total.fuel_smooth_l_per_100km;
  }
  for (std::size_t tr = 0; tr < road_.tracks.size(); ++tr) total.iri.push_back(iri(road_, int(tr)));
  if (road_.tracks.size() == 2) total.hri = hri(road_);
  for (std::size_t i = 0; i < model_.tires.size(); ++i) {
    const TireLoadResult l = whole.loads[i].result();
    report_.tire_dlc.push_back(l.dlc);
    report_.tire_lift_off_share.push_back(l.liftoff_share);
    report_.tire_damage_factor.push_back(whole.damage[i].result().damage_factor);
  }
}

// Equivalent ranges at one cycle per second of the run.
void ImpactRun::add_fatigue(std::vector<FatigueAccumulator>& tire_fatigue,
                            std::vector<FatigueAccumulator>& element_fatigue) {
  const double n_eq = std::max(1.0, report_.total.duration_s);
  const auto fatigue_of = [&](FatigueAccumulator& a, const std::string& name, const char* kind) {
    FatigueResult r = a.result();
    r.n_equivalent = n_eq;
    r.equivalent_range = std::pow(r.pseudo_damage / n_eq, 1.0 / options_.sn_exponent);
    report_.fatigue.push_back({name, kind, r});
  };
  for (std::size_t i = 0; i < model_.tires.size(); ++i) fatigue_of(tire_fatigue[i], model_.tire_names[i], "tire");
  for (std::size_t e = 0; e < model_.elements.size(); ++e)
    fatigue_of(element_fatigue[e], model_.element_names[e], "element");
}

void ImpactRun::add_features(const FeaturePeakAccumulator& features) {
  for (const FeaturePeaks& p : features.peaks()) {
    ImpactFeature f;
    f.peaks = p;
    if (p.samples > 0) {
      f.seat_az_max = p.max[0];
      f.seat_az_min = p.min[0];
      f.tire_load_min = std::numeric_limits<double>::infinity();
      f.tire_load_max = -std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < model_.tires.size(); ++t) {
        if (p.min[1 + t] < f.tire_load_min) f.tire_load_min = p.min[1 + t], f.tire_min = model_.tire_names[t];
        if (p.max[1 + t] > f.tire_load_max) f.tire_load_max = p.max[1 + t], f.tire_max = model_.tire_names[t];
      }
    }
    report_.features.push_back(std::move(f));
  }
}

void ImpactRun::add_distributions(const DistributionAccumulators& distributions) {
  ImpactDistributions d;
  std::vector<SeatAxisInfo> info;
  for (std::size_t ax : axes_)
    info.push_back({kSeatAxisName[ax], model_.channels[std::size_t(seat_[ax])].name, kSeatAxisWeighting[ax]});
  finish_distributions(d, distributions, info, model_, road_);
  // The worst segment for the rider: the highest seat a_w.
  std::size_t worst = 0;
  for (std::size_t k = 1; k < report_.segments.size(); ++k)
    if (report_.segments[k].aw > report_.segments[worst].aw) worst = k;
  if (!report_.segments.empty()) {
    const ImpactFigures& w = report_.segments[worst];
    std::size_t tire = 0;
    for (std::size_t i = 0; i < model_.tire_names.size(); ++i)
      if (model_.tire_names[i] == w.worst_tire) tire = i;
    // The pieces' lead-in where the run was cut (one linearisation, not two).
    const double lead = report_.pieces > 1 ? report_.lead_in_s : lead_in_time(model_, opt_.speed);
    worst_segment_excerpt(d, model_, contact_, road_, opt_, w.start_m, w.end_m, lead, seat_[kZ], tire);
    if (!d.excerpt_t.empty()) d.worst_segment = int(worst);
  }
  report_.distributions = std::move(d);
}

ImpactReport ImpactRun::report() {
  std::vector<PieceAccumulators> piece_acc(pieces_.size());
  if (pieces_.size() == 1) {
    const bool second_thread = options_.jobs > 1 || (options_.jobs == 0 && std::thread::hardware_concurrency() > 1);
    run_piece(pieces_.front(), piece_acc.front(), second_thread ? 1 : 0);
  } else {
    const auto errors = parallel_for(pieces_.size(), worker_count(pieces_.size(), options_.jobs),
                                     [&](std::size_t p) { run_piece(pieces_[p], piece_acc[p], 0); });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }
  std::vector<SegmentAccumulators> acc = join_pieces(piece_acc);
  PieceAccumulators joined = std::move(piece_acc.front());
  piece_acc.clear();
  if (!stream_) weight_seat_record(acc);
  SegmentAccumulators whole(static_loads_, dt_, options_.damage_exponent);
  for (const SegmentAccumulators& a : acc) whole.merge(a);

  // Fuel (cruise), per 100 km of the stretch, and the same over the smoothed profile.
  std::vector<double> smooth_energy(nseg_, 0.0);
  double smooth_total = 0;
  if (opt_.longitudinal == LongitudinalMode::cruise) {
    smooth_cruise(smooth_energy, smooth_total);
    const RoadLoad& load = model_.road_load;
    bool rolls = false;
    for (const Tire& t : model_.tires) rolls = rolls || t.rolling_resistance > 0;
    if (!rolls && !(load.drag_area > 0) && !(load.driveline_drag > 0) && !(load.driveline_viscous > 0))
      warn(fmt::format("{}: the model has no road load (no aerodynamic drag, no rolling resistance, no driveline "
                       "losses: its road_load section is empty), so the fuel figures are the roughness's share "
                       "only, the work the drive does against the suspension and the tyres, not the vehicle's "
                       "consumption",
                       model_.source));
  }
  add_segments(acc, smooth_energy);
  add_total(whole, smooth_total);
  add_fatigue(joined.tire_fatigue, joined.element_fatigue);
  check_report_finite(report_);
  if (joined.features) add_features(*joined.features);
  if (joined.distributions) add_distributions(*joined.distributions);
  return std::move(report_);
}

}  // namespace

ImpactReport assess_impact(const Model& model, const RoadProfile& road, const SimulationOptions& simulation,
                           const ImpactOptions& options) {
  return ImpactRun(model, road, simulation, options).report();
}

}  // namespace roughride
