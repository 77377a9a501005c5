// The limits every input must respect (cases/case-format.md, "Limits"). They are wide enough for
// any real vehicle, road scene and reconstruction, and narrow enough that the engine, the
// CRASH3 estimate and the fitter stay within finite arithmetic and a bounded run time and
// memory. The case reader reports a value outside them as an input error, with its location;
// the engine and the fitter check the ones they rely on again for programmatic callers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/units.h"

namespace smacfit {

// Largest magnitude (SI) any quantity of a dimension may have. Products of a few of them (an
// energy from a stiffness, a crush and a width; a delta-V from an impulse and a mass) stay far
// below the largest double.
double quantity_limit(Dimension dimension);

// What a case's sigma (or a prior's sd) of `dimension` must be: "must be >= 1e-06 m (...)",
// angles and angular rates in degrees with the SI value beside (limits::kMinSigma).
std::string minimum_sigma_requirement(Dimension dimension);

namespace limits {

// The case file itself: its size, and the number of vehicles (the engine checks every pair).
inline constexpr std::size_t kMaxCaseBytes = 16u << 20;  // 16 MiB
inline constexpr std::size_t kMaxVehicles = 20;

// The manifest of `smacfit batch` (tools/cli/batch.md): its size, as a case's, and the length of
// one of its lines (a path and four options need well under a kilobyte).
inline constexpr std::size_t kMaxManifestBytes = 16u << 20;      // 16 MiB
inline constexpr std::size_t kMaxManifestLineBytes = 64u << 10;  // 64 KiB

// Lists whose entries are looked at every step (zones and their vertices, constraints, tire
// changes) or at every evaluation of a fit (evidence items and the points of a mark).
inline constexpr std::size_t kMaxZones = 100;
inline constexpr std::size_t kMaxPolygonPoints = 1000;
inline constexpr std::size_t kMaxConstraints = 100;
// Evidence items of a kind; changes; a crush profile's depths and zone stiffnesses; a fit's
// unknowns, uncertain inputs and fixed nuisance names.
inline constexpr std::size_t kMaxListEntries = 1000;
inline constexpr std::size_t kMaxPoints = 10000;     // of a tire mark
inline constexpr std::size_t kMaxTableRows = 10000;  // of a steer or brake table

// The YAML of a case: lists and maps nested at most this deep (a case needs fewer than 10
// levels; the limit keeps every walk of the document short), and lists of at most this many
// items kept while reading (the longest any field may have, above; the items past it are
// counted for the message, not kept).
inline constexpr std::size_t kMaxNesting = 64;
inline constexpr std::size_t kMaxListLength = 10000;
// Problems listed for one case (the rest are counted): a hostile file cannot make the list
// of problems larger than the file.
inline constexpr std::size_t kMaxProblems = 1000;

// Masses and inertias: from a light object to the heaviest road train (the lower bounds keep
// the divisions by them finite).
inline constexpr double kMinMass = 1.0;          // kg
inline constexpr double kMaxMass = 1.0e6;        // kg
inline constexpr double kMinYawInertia = 0.01;   // kg m^2
inline constexpr double kMaxYawInertia = 1.0e9;  // kg m^2

// A body's outline: lengths, widths, wheelbases and tracks.
inline constexpr double kMinBodyLength = 0.01;    // m
inline constexpr double kMaxBodyLength = 1000.0;  // m (a fixed object may be a long wall)

// CRASH3 B and SMAC Kv: B divides A^2 in G = A^2 / 2B, and Kv is a pressure per crush; at most
// the magnitude of any force per area (quantity_limit).
inline constexpr double kMinStiffness = 1.0;  // N/m^2

// A trailer's hitch on the towing vehicle: on it, or on a drawbar at most this far behind its
// rear bumper; and the articulation's stops, at most a half turn (the trailer folded back).
inline constexpr double kMaxHitchBehindRear = 2.0;        // m
inline constexpr double kMaxArticulationStopDeg = 180.0;  // deg

// The steering system (SMAC-87): the road wheels' stops short of a right angle, a pneumatic
// trail shorter than any tire's contact patch; and the weight transfer's arm of the collision
// force, within the height of any vehicle. Each bound is exclusive.
inline constexpr double kMaxSteeringAngleDeg = 90.0;  // deg
inline constexpr double kMaxPneumaticTrail = 0.3;     // m
inline constexpr double kMaxPitchArm = 3.0;           // m, either side of the CG

// A case's every sigma of the evidence and sd of a prior: at least a millionth of its SI unit
// (1 µm, 1 µrad, 1 µm/s, 1e-6 of a factor), far below any measurement. A smaller one (5e-324
// is > 0) makes a normalized residual, a difference of at most a quantity's limit divided by
// it, or its square overflow: the fit would fail at every point with nothing located.
inline constexpr double kMinSigma = 1.0e-6;

// Crush evidence.
inline constexpr double kMaxCrushDepth = 10.0;   // m
inline constexpr double kMaxCrushWidth = 100.0;  // m
// How far a case's crush profile may reach past the damaged side (its width beyond the side's
// length, its centre beyond an end), as a fraction of that length: damage wraps a corner a
// little, not metres.
inline constexpr double kCrushWrapFraction = 0.1;

// Numerics of a run: the time steps, the length of a run and the steps it may take (max_time
// over the smallest of the three steps).
inline constexpr double kMinTimeStep = 1.0e-5;  // s
inline constexpr double kMaxTimeStep = 0.1;     // s
inline constexpr double kMaxRunTime = 3600.0;   // s
inline constexpr double kMaxSteps = 1.0e6;

// The fit: quasi-random starts, Monte Carlo samples and threads.
inline constexpr std::int64_t kMaxStarts = 1000;
inline constexpr int kMaxMonteCarloSamples = 10000;
// Posterior samples: each is a simulation (about 2 ms), so a million is about half an hour on
// one core; the sampler's walkers, at least a pair (each moves against another), and at most as
// many as a step can evaluate in a reasonable time.
inline constexpr int kMaxPosteriorSamples = 1000000;
inline constexpr int kMinPosteriorWalkers = 2;
inline constexpr int kMaxPosteriorWalkers = 10000;
inline constexpr int kMaxThreads = 256;
// The guards of one fit's run (fit.max_wall_seconds, fit.max_evaluations): a week of wall-clock
// time, and ten million evaluations (about six hours at 2 ms each).
inline constexpr double kMinFitWallSeconds = 1.0e-3;    // s
inline constexpr double kMaxFitWallSeconds = 604800.0;  // s
inline constexpr std::int64_t kMaxFitEvaluations = 10000000;

}  // namespace limits
}  // namespace smacfit
