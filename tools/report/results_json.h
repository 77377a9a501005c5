// The `--json` result objects of cases/case-format.md ("Results"), plus our own
// additions (marked in cases/case-format.md). SI units, angles in degrees.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/simulate.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// Result of `smacfit simulate`. SMAC-87 extensions: per vehicle its `trailer` (articulated
// vehicles) and `steering` (a steering block), and the case's `constraints`.
nlohmann::json simulation_result_json(const CaseFile& case_file, const SimulationResult& result);

// The SMAC-87 extension results of a run, shared by `simulate` and `fit`: each vehicle's
// `steering` and `trailer` added to the entries of `vehicles` (one per vehicle, same order),
// and, when the case has impulsive constraints, `constraints` (form, magnitudes and what each
// delivered; SI, so angular stiffness in N m/rad) and `energy.constraint` in `json`.
void add_vehicle_extensions(const Scenario& scenario, const SimulationResult& result,
                            nlohmann::json* vehicles);
void add_constraints(const Scenario& scenario, const SimulationResult& result,
                     nlohmann::json* json);

// A body's separations in the results (cases/case-format.md, "Results"): `separation` is its
// primary separation, the end of the primary collision, which departure evidence is compared
// with; `last_contact` the end of the last contact of the whole run (a later collision's, in
// the run-out, included), with the same fields. Each: time, speed, direction (earth heading of
// the CG velocity), yaw rate, and with `with_pose` the CG position and heading. A body that
// took part only in a later collision has `last_contact` and no `separation`.
void add_separations(const VehicleOutcome& outcome, bool with_pose, nlohmann::json* body);
// Whether a body's last contact ended after its primary separation (a later collision): what
// the printed and drawn tables show besides the separation.
bool last_contact_is_later(const VehicleOutcome& outcome);

// `--outline`: the deformed outline of every vehicle (free surface of its radial vectors) at
// its (primary) separation and at the end of the run, in earth axes, plus the undeformed
// outline in vehicle axes; an articulated vehicle's trailer likewise under `trailer`.
nlohmann::json outline_json(const SimulationResult& result);

// The id of body `body` of a result, as contacts, peripheries and StepRecord index them:
// vehicles first, then the trailers ("<vehicle> trailer") in the order of their vehicles.
const std::string& body_id(const SimulationResult& result, int body);

// Program version, e.g. "0.1.0".
const char* program_version();

}  // namespace smacfit
