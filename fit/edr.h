// Event data recorder evidence (fit/fit.md, "EDR evidence"): the recorded delta-V pulse against
// the simulated velocity change at the module, and the pre-crash speed record against the
// approach modelled backwards from the impact state.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "core/simulate.h"
#include "fit/parameters.h"
#include "fit/residuals.h"

namespace smacfit {

// Coasting before contact (brake off, accelerator released): rolling resistance plus
// aerodynamic drag, a = f_r g + rho Cd A v^2 / (2 m).
//   f_r = 0.013: passenger-car tyres on a dry paved road, 0.010 .. 0.015 (T. D. Gillespie,
//     Fundamentals of Vehicle Dynamics, SAE 1992, ch. 4);
//   rho = 1.2 kg/m^3, air at 20 deg C at sea level;
//   Cd A = 0.75 m^2, a mid-size car (Cd about 0.32, frontal area about 2.3 m^2; W.-H. Hucho,
//     Aerodynamics of Road Vehicles, SAE 1998). Engine braking is not modelled (it is in the
//     driver's speed change below).
inline constexpr double kRollingResistance = 0.013;
inline constexpr double kAirDensity = 1.2;  // kg/m^3
inline constexpr double kDragArea = 0.75;   // m^2
// An accelerator pedal at or below this fraction of full travel is released (coasting); above
// it, or not recorded, the driver drives: the propulsive force is not known, and the speed is
// the one the driver holds (no deceleration of the model's own).
inline constexpr double kAcceleratorOn = 0.05;
// With the brake off, what the driver does to the speed between samples (throttle, engine
// braking, gear changes) is not known: it is a random walk of the speed, of variance
// kDriverSpeedDiffusion times the time driven (sd 0.5 m/s over 1 s, 1.1 m/s over 5 s; about
// 0.05 g of unrecorded acceleration over a second; ours). The samples themselves show what the
// driver did; the model adds no trend of its own.
inline constexpr double kDriverSpeedDiffusion = 0.25;  // m^2/s^3
// Part 563, section 563.8, Table III: indicated vehicle speed accurate to +-1 km/h. Taken as the
// least sd of a record's calibration error, common to all of its speeds.
inline constexpr double kIndicatedSpeedAccuracy = 1.0 / 3.6;  // m/s
// A pre-crash sample with the brake on whose recorded speed changes at this deceleration or
// more (g) to or from a neighbouring sample is taken during hard braking: wheel-speed based
// speeds under-read when the wheels lock or ABS cycles, so its sigma is widened by this
// fraction of its speed, in quadrature (ours).
inline constexpr double kHardBrakingDeceleration = 0.4;  // g
inline constexpr double kHardBrakingSpeedFraction = 0.10;

// The deceleration of a vehicle before contact (m/s^2 and 1/m).
struct PreCrashModel {
  double braking = 0;   // m/s^2, brake on (the fitted <vehicle>.braking_deceleration times g)
  double coasting = 0;  // m/s^2, brake off, accelerator released: rolling resistance f_r g
  double drag = 0;      // 1/m, rho Cd A / (2 m): drag deceleration drag * v^2, braking or coasting
};

// How the interval after a pre-crash sample is driven (up to the next sample or contact).
enum class PreCrashDriving {
  Braking,   // brake on
  Coasting,  // brake off, accelerator recorded as released (kAcceleratorOn)
  Driven,    // brake off, accelerator pressed or not recorded: the driver holds the speed
};
PreCrashDriving interval_driving(const EdrPreCrashSample& sample);

// The model of a vehicle of `mass` (kg) with a braking deceleration of `braking_g` (in g).
PreCrashModel pre_crash_model(double mass, double braking_g);

// The modelled speed (m/s) at each pre-crash sample's time, the vehicle reaching `impact_speed`
// (m/s) at recorder time `contact_time` (s). Backwards from contact, each interval between
// samples is driven as the earlier sample records it (interval_driving), the last sample's
// state holding up to contact: braking and coasting under a constant deceleration a0 (braking,
// or rolling resistance) and drag k, going back a time s from speed v0 gives
//   v = c tan(atan(v0 / c) + sqrt(a0 k) s),  c = sqrt(a0 / k)   (k > 0),
//   v = v0 + a0 s                                             (k = 0);
// driven, the speed holds. A sample at or after contact gets the impact speed.
std::vector<double> pre_crash_speeds(const std::vector<EdrPreCrashSample>& samples,
                                     double contact_time, double impact_speed,
                                     const PreCrashModel& model);

// Which pre-crash samples were taken during hard braking (kHardBrakingDeceleration).
std::vector<bool> hard_braking_samples(const std::vector<EdrPreCrashSample>& samples);

// Sigma (m/s) of a pre-crash speed on its own (resolution, sampling), widened during hard
// braking.
double pre_crash_sigma(const EdrEvidence& edr, const EdrPreCrashSample& sample, bool hard);

// The EDR item of a vehicle, or nullptr (the case rules allow one per vehicle).
const EdrEvidence* edr_of(const Scenario& scenario, int vehicle);

// Sd of ln of the record's calibration factor <vehicle>.edr_speed_scale (its prior):
// edr.speed_scale_sd, and at least Part 563's +-1 km/h at the record's highest speed.
double speed_scale_log_sd(const EdrEvidence& edr);

// Per pre-crash sample, the time (s) the driver drives (brake off) from it to contact at
// recorder time `contact_time`, over the intervals between it and the next sample (0 for a
// sample at or after contact, and for an interval braked).
std::vector<double> driven_durations(const std::vector<EdrPreCrashSample>& samples,
                                     double contact_time);

// The pre-crash record compared with the model: the record is scale x (modelled speed + the
// driver's change, a random walk over the driven time, kDriverSpeedDiffusion) + each sample's
// own error (pre_crash_sigma). The covariance of the samples is whitened by a Kalman filter
// run backwards from contact, where the driver's change is zero: each sample is compared with
// `expected`, scale x its modelled speed plus the driver's change predicted from the samples
// after it, with `sigma` the sd of that prediction's error (its own sigma and the driver's
// change since the samples after it). Sum ((expected - recorded) / sigma)^2 is the chi-square
// of the record under that covariance.
struct PreCrashComparison {
  std::vector<double> expected;  // m/s
  std::vector<double> sigma;     // m/s
};
PreCrashComparison compare_pre_crash(const EdrEvidence& edr, const std::vector<double>& modelled,
                                     double contact_time, double scale);

// Sigma (m/s) of a recorded delta-V sample: max(fraction * |dv|, floor).
double delta_v_sigma(const EdrEvidence& edr, double recorded);

// Records, during a run, what the EDR residuals need: each recorder's first contact (time and
// forward speed of its vehicle) and its simulated delta-V at the recorded times shifted by its
// time zero. The delta-V is what the module's accelerometers integrate: the change of the
// module point's velocity v_cg + omega x r, rotated into the vehicle axes step by step, from
// the first record with a collision force on (that force acts over the step after it). Samples
// between records are interpolated linearly; every array is sized before the run, so the
// observer does not allocate while it records.
class EdrRecorder : public StepObserver {
 public:
  // `time_zeros`: per item of `items`, recorder time zero minus first contact (s).
  EdrRecorder(const std::vector<EdrEvidence>& items, const std::vector<double>& time_zeros);
  void record(const StepRecord& step) override;
  // Completes the samples past the end of the run (the last value holds).
  void finish();

  struct Track {
    int vehicle = 0;
    Vec2 module{0, 0};
    double time_zero = 0;
    bool started = false;          // a record has been seen
    bool contact = false;          // the vehicle has been in contact
    double contact_time = 0;       // s, simulation time of the first contact
    double impact_speed = 0;       // m/s, forward speed at first contact
    double initial_speed = 0;      // m/s, forward speed at the first record
    double previous_time = 0;      // s
    Vec2 previous_velocity{0, 0};  // m/s, earth, of the module point
    double previous_heading = 0;   // rad
    double previous_gap = 0;       // m, closest outline gap at the previous record (before contact)
    Vec2 delta_v{0, 0};            // m/s, vehicle axes, cumulative from first contact
    // Per channel (0 longitudinal, 1 lateral): recorder times, simulated values, next sample.
    std::array<std::vector<double>, 2> times;
    std::array<std::vector<double>, 2> simulated;
    std::array<std::size_t, 2> next{0, 0};
  };
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  std::vector<Track> tracks_;
};

// Passes every step to two observers.
class TeeObserver : public StepObserver {
 public:
  TeeObserver(StepObserver* first, StepObserver* second) : first_(first), second_(second) {}
  void record(const StepRecord& step) override {
    first_->record(step);
    second_->record(step);
  }

 private:
  StepObserver* first_;
  StepObserver* second_;
};

// Number of residuals of the EDR items (all counted as measurements).
int edr_residual_count(const Evidence& evidence);

// The time zero of each EDR item at the unknowns `values` (0 when it is not fitted, clamped to
// the item's window).
std::vector<double> edr_time_zeros(const Evidence& evidence, const ParameterSet& parameters,
                                   const std::vector<double>& values);

// Appends the EDR blocks: per item "edr <vehicle> longitudinal delta-V", "... lateral delta-V"
// (the simulated pulse times the recorder's gain <vehicle>.edr_scale against the record) and
// "... pre-crash speed" (compare_pre_crash: the modelled speeds times the calibration factor
// <vehicle>.edr_speed_scale, a hard-braking sample's component marked "(hard braking)"), each
// with the record's times. `scenario` is the simulated one (for the masses).
void add_edr_blocks(const Scenario& scenario, const Evidence& evidence,
                    const ParameterSet& parameters, const std::vector<double>& values,
                    const EdrRecorder& recorder, std::vector<ResidualBlock>* blocks);

// Perturbs every recorded value by a normal draw of its sigma (Monte Carlo): each delta-V
// sample, and each pre-crash speed (kept >= 0) with its sigma widened during hard braking, plus
// a draw of the driver's change over the driven time since it (contact taken at recorder time
// 0). The calibration factors are drawn with the priors.
void perturb_edr(std::vector<EdrEvidence>* items, std::mt19937_64& rng);

}  // namespace smacfit
