#include "fit/edr.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/planar.h"

namespace smacfit {

namespace {

// Speed after going back a time `s` (s) from speed `v0` (m/s) under a deceleration
// a0 + k v^2 (m/s^2): the solution of dv/ds = a0 + k v^2 (see pre_crash_speeds).
double speed_back(double v0, double a0, double k, double s) {
  if (s <= 0) return v0;
  if (a0 <= 0 && k <= 0) return v0;
  if (k <= 0) return v0 + a0 * s;
  if (a0 <= 0) return v0 / std::max(1e-12, 1.0 - k * v0 * s);  // dv/ds = k v^2
  const double c = std::sqrt(a0 / k);
  // The tangent's argument stays below pi/2 for any realistic record (c is over 100 m/s for a
  // coasting car); clamped so that an absurd trial stays finite.
  const double angle = std::min(std::atan(v0 / c) + std::sqrt(a0 * k) * s, 1.5);
  return c * std::tan(angle);
}

std::string time_label(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "t = %+.3f s", t);
  return text;
}

// The smallest outline gap (m, <= 0 when overlapping) between the vehicle `vehicle` and any
// body that is not its own (its trailer excluded); +infinity without peripheries.
double closest_gap(const StepRecord& step, int vehicle) {
  if (step.peripheries == nullptr || step.peripheries->size() != step.states->size()) {
    return std::numeric_limits<double>::infinity();
  }
  const auto& states = *step.states;
  const auto& peripheries = *step.peripheries;
  const std::size_t own = static_cast<std::size_t>(vehicle);
  const int own_trailer = step.trailer_body != nullptr ? (*step.trailer_body)[own] : -1;
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < states.size(); ++j) {
    if (j == own || static_cast<int>(j) == own_trailer) continue;
    gap = std::min(gap, outline_gap(peripheries[own], states[own].position, states[own].heading,
                                    peripheries[j], states[j].position, states[j].heading));
  }
  return gap;
}

void add_row(ResidualBlock* block, const std::string& component, double time, double measured,
             double simulated, double sigma) {
  block->components.push_back(component);
  block->times.push_back(time);
  block->measured.push_back(measured);
  block->simulated.push_back(simulated);
  block->sigma.push_back(sigma);
  block->normalized.push_back((simulated - measured) / sigma);
  block->counted.push_back(true);
}

}  // namespace

PreCrashDriving interval_driving(const EdrPreCrashSample& sample) {
  if (sample.brake) return PreCrashDriving::Braking;
  if (sample.accelerator && *sample.accelerator <= kAcceleratorOn) return PreCrashDriving::Coasting;
  return PreCrashDriving::Driven;
}

PreCrashModel pre_crash_model(double mass, double braking_g) {
  PreCrashModel model;
  model.braking = braking_g * kGravity;
  model.coasting = kRollingResistance * kGravity;
  model.drag = mass > 0 ? kAirDensity * kDragArea / (2.0 * mass) : 0.0;
  return model;
}

std::vector<double> pre_crash_speeds(const std::vector<EdrPreCrashSample>& samples,
                                     double contact_time, double impact_speed,
                                     const PreCrashModel& model) {
  std::vector<double> speeds(samples.size(), impact_speed);
  // Backwards from contact: the speed at the end of the interval that follows sample k.
  double speed = impact_speed;
  double end = contact_time;
  for (std::size_t k = samples.size(); k-- > 0;) {
    const double start = samples[k].time;
    if (start >= contact_time) {
      speeds[k] = impact_speed;
      continue;
    }
    switch (interval_driving(samples[k])) {
      case PreCrashDriving::Braking:
        speed = speed_back(speed, model.braking, model.drag, end - start);
        break;
      case PreCrashDriving::Coasting:
        speed = speed_back(speed, model.coasting, model.drag, end - start);
        break;
      case PreCrashDriving::Driven:
        break;  // the driver holds the speed; what else he did is the random walk
    }
    speeds[k] = speed;
    end = start;
  }
  return speeds;
}

std::vector<double> driven_durations(const std::vector<EdrPreCrashSample>& samples,
                                     double contact_time) {
  std::vector<double> durations(samples.size(), 0.0);
  double end = contact_time;
  double driven = 0.0;
  for (std::size_t k = samples.size(); k-- > 0;) {
    const double start = samples[k].time;
    if (start >= contact_time) continue;
    if (interval_driving(samples[k]) != PreCrashDriving::Braking) driven += end - start;
    durations[k] = driven;
    end = start;
  }
  return durations;
}

PreCrashComparison compare_pre_crash(const EdrEvidence& edr, const std::vector<double>& modelled,
                                     double contact_time, double scale) {
  const std::vector<EdrPreCrashSample>& samples = edr.pre_crash;
  const std::vector<bool> hard = hard_braking_samples(samples);
  const std::vector<double> driven = driven_durations(samples, contact_time);
  PreCrashComparison out;
  out.expected.assign(samples.size(), 0.0);
  out.sigma.assign(samples.size(), 0.0);
  // The state is the driver's change in the record's units (scale x modelled - recorded, less
  // the sample's own error): zero at contact, a random walk backwards from it. Its estimate
  // from the samples after the current one, and the estimate's variance (m/s, m^2/s^2).
  double predicted = 0.0;
  double variance = 0.0;
  double previous_driven = 0.0;
  for (std::size_t k = samples.size(); k-- > 0;) {
    variance += kDriverSpeedDiffusion * (driven[k] - previous_driven);
    previous_driven = driven[k];
    const double own = pre_crash_sigma(edr, samples[k], hard[k]);
    const double total = variance + own * own;
    const double residual = scale * modelled[k] - samples[k].speed;
    out.expected[k] = scale * modelled[k] - predicted;
    out.sigma[k] = std::sqrt(total);
    const double gain = variance / total;
    predicted += gain * (residual - predicted);
    variance -= gain * variance;
  }
  return out;
}

const EdrEvidence* edr_of(const Scenario& scenario, int vehicle) {
  for (const EdrEvidence& edr : scenario.evidence.edr) {
    if (edr.vehicle == vehicle) return &edr;
  }
  return nullptr;
}

double speed_scale_log_sd(const EdrEvidence& edr) {
  double highest = 0.0;
  for (const EdrPreCrashSample& sample : edr.pre_crash) highest = std::max(highest, sample.speed);
  const double floor = highest > 0 ? kIndicatedSpeedAccuracy / highest : 0.0;
  return std::max(edr.speed_scale_sd, floor);
}

std::vector<bool> hard_braking_samples(const std::vector<EdrPreCrashSample>& samples) {
  std::vector<bool> hard(samples.size(), false);
  const double limit = kHardBrakingDeceleration * kGravity;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double dt = samples[k + 1].time - samples[k].time;
    if (dt <= 0) continue;
    const double deceleration = (samples[k].speed - samples[k + 1].speed) / dt;
    if (deceleration < limit) continue;
    if (samples[k].brake) hard[k] = true;
    if (samples[k + 1].brake) hard[k + 1] = true;
  }
  return hard;
}

double pre_crash_sigma(const EdrEvidence& edr, const EdrPreCrashSample& sample, bool hard) {
  if (!hard) return edr.speed_sigma;
  return std::hypot(edr.speed_sigma, kHardBrakingSpeedFraction * sample.speed);
}

double delta_v_sigma(const EdrEvidence& edr, double recorded) {
  return std::max(edr.delta_v_sigma_floor, edr.delta_v_sigma_fraction * std::abs(recorded));
}

EdrRecorder::EdrRecorder(const std::vector<EdrEvidence>& items,
                         const std::vector<double>& time_zeros) {
  tracks_.resize(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    Track& track = tracks_[i];
    track.vehicle = items[i].vehicle;
    track.module = items[i].module;
    track.time_zero = time_zeros[i];
    track.times = {items[i].longitudinal.times, items[i].lateral.times};
    for (int channel = 0; channel < 2; ++channel) {
      track.simulated[channel].assign(track.times[channel].size(), 0.0);
    }
  }
}

void EdrRecorder::record(const StepRecord& step) {
  const auto& states = *step.states;
  for (Track& track : tracks_) {
    const VehicleState& state = states[static_cast<std::size_t>(track.vehicle)];
    // The module in earth axes, and its velocity v_cg + omega x r (planar: omega x r is
    // yaw_rate * perp(r) in the right-handed X, Y of the SAE frame).
    const Vec2 arm = Rotation(state.heading).apply(track.module);
    const Vec2 velocity = state.velocity + state.yaw_rate * perp(arm);
    if (!track.started) {
      track.started = true;
      track.initial_speed = state.forward_velocity();
      track.impact_speed = track.initial_speed;
    }
    const bool force_on =
        (*step.collision_force)[static_cast<std::size_t>(track.vehicle)].squaredNorm() > 0.0;
    if (!track.contact) {
      const double gap = closest_gap(step, track.vehicle);
      if (force_on) {
        // The force found at this record acts over the next step: this is the impact state.
        // The outlines met between the previous record (gap > 0) and this one (overlapping):
        // first contact is where the gap, linear in between, reaches 0, so that it moves
        // continuously with the trial's unknowns rather than in steps of the time step.
        track.contact = true;
        track.contact_time = step.time;
        if (std::isfinite(track.previous_gap) && track.previous_gap > 0 && gap < 0) {
          const double f = track.previous_gap / (track.previous_gap - gap);
          track.contact_time = track.previous_time + f * (step.time - track.previous_time);
        }
        track.impact_speed = state.forward_velocity();
        track.delta_v.setZero();
      }
      track.previous_gap = gap;
    } else {
      // The velocity change of the step, rotated into the vehicle axes at the step's mean
      // heading: what a body-fixed accelerometer integrates.
      const double mean_heading = 0.5 * (state.heading + track.previous_heading);
      const Vec2 change = velocity - track.previous_velocity;
      const Vec2 before = track.delta_v;
      track.delta_v += Rotation(mean_heading).apply_inverse(change);
      const double span = step.time - track.previous_time;
      for (int channel = 0; channel < 2; ++channel) {
        const std::vector<double>& times = track.times[channel];
        std::size_t& next = track.next[channel];
        while (next < times.size()) {
          const double at = track.contact_time + track.time_zero + times[next];
          if (at > step.time) break;
          double value = 0.0;
          if (at > track.previous_time && span > 0) {
            const double f = (at - track.previous_time) / span;
            value = (1.0 - f) * before[channel] + f * track.delta_v[channel];
          } else if (at > track.contact_time) {
            value = before[channel];  // between first contact and the first force: 0
          }
          track.simulated[channel][next] = value;
          ++next;
        }
      }
    }
    track.previous_time = step.time;
    track.previous_velocity = velocity;
    track.previous_heading = state.heading;
  }
}

void EdrRecorder::finish() {
  for (Track& track : tracks_) {
    for (int channel = 0; channel < 2; ++channel) {
      for (std::size_t k = track.next[channel]; k < track.times[channel].size(); ++k) {
        const double at = track.contact_time + track.time_zero + track.times[channel][k];
        // Without contact there is no pulse; before contact none yet.
        track.simulated[channel][k] =
            track.contact && at > track.contact_time ? track.delta_v[channel] : 0.0;
      }
      track.next[channel] = track.times[channel].size();
    }
  }
}

int edr_residual_count(const Evidence& evidence) {
  int count = 0;
  for (const EdrEvidence& edr : evidence.edr) {
    count += static_cast<int>(edr.longitudinal.times.size() + edr.lateral.times.size() +
                              edr.pre_crash.size());
  }
  return count;
}

std::vector<double> edr_time_zeros(const Evidence& evidence, const ParameterSet& parameters,
                                   const std::vector<double>& values) {
  std::vector<double> out;
  out.reserve(evidence.edr.size());
  for (const EdrEvidence& edr : evidence.edr) {
    const int index = parameters.find(UnknownKind::EdrTimeZero, edr.vehicle);
    const double value = index >= 0 ? values[static_cast<std::size_t>(index)] : 0.0;
    out.push_back(std::clamp(value, edr.time_zero_min, edr.time_zero_max));
  }
  return out;
}

void add_edr_blocks(const Scenario& scenario, const Evidence& evidence,
                    const ParameterSet& parameters, const std::vector<double>& values,
                    const EdrRecorder& recorder, std::vector<ResidualBlock>* blocks) {
  const auto value_of = [&](UnknownKind kind, int vehicle, double fallback) {
    const int index = parameters.find(kind, vehicle);
    return index >= 0 ? values[static_cast<std::size_t>(index)] : fallback;
  };
  for (std::size_t i = 0; i < evidence.edr.size(); ++i) {
    const EdrEvidence& edr = evidence.edr[i];
    const EdrRecorder::Track& track = recorder.tracks()[i];
    const std::string& id = scenario.vehicles[static_cast<std::size_t>(edr.vehicle)].id;
    // The recorder's gain: the record is gain times the true pulse (fit/fit.md).
    const double gain = value_of(UnknownKind::EdrScale, edr.vehicle, 1.0);
    const std::array<const TimeTable*, 2> channels = {&edr.longitudinal, &edr.lateral};
    const std::array<const char*, 2> names = {"longitudinal", "lateral"};
    for (int channel = 0; channel < 2; ++channel) {
      const TimeTable& table = *channels[channel];
      if (table.empty()) continue;
      ResidualBlock block;
      block.evidence = "edr " + id + " " + names[channel] + " delta-V";
      for (std::size_t k = 0; k < table.times.size(); ++k) {
        add_row(&block, time_label(table.times[k]), table.times[k], table.values[k],
                gain * track.simulated[channel][k], delta_v_sigma(edr, table.values[k]));
      }
      blocks->push_back(std::move(block));
    }
    if (edr.pre_crash.empty()) continue;
    const double time_zero = std::clamp(value_of(UnknownKind::EdrTimeZero, edr.vehicle, 0.0),
                                        edr.time_zero_min, edr.time_zero_max);
    const double braking_g = value_of(UnknownKind::BrakingDeceleration, edr.vehicle,
                                      kBrakingDecelerationFraction * scenario.surface.friction);
    const double scale = value_of(UnknownKind::EdrSpeedScale, edr.vehicle, 1.0);
    const PreCrashModel model =
        pre_crash_model(scenario.vehicles[static_cast<std::size_t>(edr.vehicle)].mass, braking_g);
    // First contact is at recorder time -time_zero.
    const std::vector<double> speeds =
        pre_crash_speeds(edr.pre_crash, -time_zero, track.impact_speed, model);
    const PreCrashComparison compared = compare_pre_crash(edr, speeds, -time_zero, scale);
    const std::vector<bool> hard = hard_braking_samples(edr.pre_crash);
    ResidualBlock block;
    block.evidence = "edr " + id + " pre-crash speed";
    for (std::size_t k = 0; k < edr.pre_crash.size(); ++k) {
      const EdrPreCrashSample& sample = edr.pre_crash[k];
      add_row(&block, time_label(sample.time) + (hard[k] ? " (hard braking)" : ""), sample.time,
              sample.speed, compared.expected[k], compared.sigma[k]);
    }
    blocks->push_back(std::move(block));
  }
}

void perturb_edr(std::vector<EdrEvidence>* items, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (EdrEvidence& edr : *items) {
    for (TimeTable* channel : {&edr.longitudinal, &edr.lateral}) {
      for (double& dv : channel->values) dv += delta_v_sigma(edr, dv) * normal(rng);
    }
    const std::vector<bool> hard = hard_braking_samples(edr.pre_crash);
    const std::vector<double> driven = driven_durations(edr.pre_crash, 0.0);
    // The driver's change, a random walk backwards from contact.
    double change = 0.0;
    double previous_driven = 0.0;
    for (std::size_t k = edr.pre_crash.size(); k-- > 0;) {
      change += std::sqrt(kDriverSpeedDiffusion * (driven[k] - previous_driven)) * normal(rng);
      previous_driven = driven[k];
      EdrPreCrashSample& sample = edr.pre_crash[k];
      const double sigma = pre_crash_sigma(edr, sample, hard[k]);
      sample.speed = std::max(0.0, sample.speed + change + sigma * normal(rng));
    }
  }
}

}  // namespace smacfit
