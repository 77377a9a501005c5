// The reader of the case format's blocks (internal to tools/case): one CaseParser reads one
// document into a CaseFile, reporting every problem with its field path. Its members are
// defined by block: the basic values in case_fields.cpp, the vehicles in case_vehicles.cpp, the
// road and the run (surface, start, constraints, simulation) in case_road.cpp, the evidence in
// case_evidence.cpp, the fit in case_fit.cpp, the road geometry of the diagram in case_site.cpp
// and the document's root in case_reader.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/limits.h"
#include "core/scenario.h"
#include "fit/fit_spec.h"
#include "tools/case/case_fields.h"
#include "tools/case/case_reader.h"
#include "tools/case/unit_hints.h"

namespace smacfit::case_reading {

// What the model holds for a value the file gives but the reader cannot read (its problem is
// reported): no number, so that no rule compares another value with it.
inline constexpr double kUnread = std::numeric_limits<double>::quiet_NaN();

int saturated_int(std::int64_t value);

class CaseParser {
 public:
  CaseParser(Reporter& reporter, CaseFile& case_file, UnitLog& units_written)
      : reporter_(reporter),
        case_file_(case_file),
        scenario_(case_file.scenario),
        fit_(case_file.fit),
        site_(case_file.site),
        units_written_(units_written) {}

  void read_root(const Field& root);
  // The model's rules (Scenario::validate) over what was read, with or without problems of the
  // reader's own, each problem at its field in the file, its value quoted as written; those the
  // reader has already told (Reporter::settled) are not reported again.
  void add_rule_problems();

 private:
  // ---- Where the model's fields are in the file (case_reader.cpp)

  // The model's field at `model_path` (and everything under it) was read from `file_path`: a
  // wheel's value from a group key ("cornering_stiffness.front"), a pair from one value
  // ("track"). Paths as the rules name them, from the root.
  void alias(const std::string& model_path, const std::string& file_path);
  // The list item at `model_path` is the file's `file_path`: the reader put the list in order.
  void reorder(const std::string& model_path, const std::string& file_path);
  std::string file_path(const std::string& model_path) const;

  // ---- Diagnostics and basic values (case_fields.cpp)

  void error(const Field& field, const std::string& message);
  void error(const Quantity& quantity, const std::string& message);
  bool expect_map(const Field& field, std::string_view what);
  bool expect_sequence(const Field& field, std::string_view what);
  std::optional<std::string> read_text(const Field& field);
  std::optional<std::int64_t> read_integer(const Field& field);
  std::optional<Quantity> read_quantity(const Field& field, Dimension dimension);
  std::optional<Quantity> within_limit(const Quantity& quantity, Dimension dimension);
  std::optional<Quantity> optional_quantity(MapFields& map, std::string_view key,
                                            Dimension dimension);
  std::optional<Quantity> required_quantity(MapFields& map, std::string_view key,
                                            Dimension dimension);
  void read_value(MapFields& map, std::string_view key, Dimension dimension, double* target);
  void read_required_value(MapFields& map, std::string_view key, Dimension dimension,
                           double* target);
  std::optional<Vec2> read_point(const Field& field);
  bool within_count(const Field& list, std::size_t limit, std::string_view what);
  std::vector<Vec2> read_points(const Field& field, std::size_t limit = limits::kMaxPoints);
  TimeTable read_table(const Field& field, Dimension value_dimension);
  std::optional<int> read_vehicle_reference(MapFields& map);
  std::string defined_vehicles() const;
  std::optional<bool> read_bool(const Field& field);
  std::optional<std::uint64_t> read_seed(const Field& field);

  // ---- vehicles: geometry, tires, structure, controls, steering, trailer (case_vehicles.cpp)

  template <class T, std::size_t N, class ReadValue>
  std::array<std::optional<T>, N> read_per_wheel(const Field& field,
                                                 const std::array<std::string_view, N>& wheels,
                                                 WheelGroups groups, ReadValue read_value);
  std::optional<double> read_wheel_quantity(const Field& field, Dimension dimension);
  template <std::size_t N = kWheelCount>
  std::array<std::optional<double>, N> read_wheel_quantities(
      const Field& field, WheelGroups groups, Dimension dimension,
      const std::array<std::string_view, N>& wheels = kWheelNames);
  void read_vehicles(const Field& field);
  void read_vehicle(const Field& field, Vehicle& vehicle);
  void read_fixed_object(MapFields& map, Vehicle& vehicle);
  void read_geometry(const Field& field, Geometry& geometry);
  void read_tracks(MapFields& map, const Field& field, Geometry& geometry);
  void read_tires(const Field& field, TireProperties& tires);
  std::optional<Structure> read_structure(const Field& field);
  Crash3Stiffness read_crash3_stiffness(const Field& field);
  void read_restitution(const Field& field, Restitution& restitution);
  void read_controls(const Field& field, Controls& controls);
  template <std::size_t N>
  std::array<std::optional<TimeTable>, N> read_brake_tables(
      const Field& field, const std::array<std::string_view, N>& wheels);
  void read_changes(const Field& field, std::vector<PropertyChange>& changes);
  void read_tire_change(const Field& field, PropertyChange& change);
  void read_steering(const Field& field, SteeringSystem& steering);
  void read_weight_transfer(const Field& field, WeightTransfer& transfer);
  std::optional<Trailer> read_trailer(const Field& field);
  void read_trailer_geometry(const Field& field, Trailer& trailer);
  void read_hitch(const Field& field, Trailer& trailer);
  std::array<std::optional<double>, 2> read_trailer_wheel_quantities(const Field& field,
                                                                     Dimension dimension);
  void read_trailer_tires(const Field& field, Trailer& trailer);
  void read_trailer_controls(const Field& field, Trailer& trailer);
  void read_articulation(const Field& field, Trailer& trailer);

  // ---- surface, start, constraints, simulation (case_road.cpp)

  struct PartDimensions {
    Dimension stiffness;
    Dimension damping;
    Dimension max_impulse;
  };

  void read_surface(const Field& field);
  void read_zone(const Field& field);
  void read_half_plane(const Field& field, FrictionZone& zone);
  void read_start(const Field& field);
  void read_start_state(const Field& field, const Vehicle& vehicle, StartState& state);
  void read_constraints(const Field& field);
  void read_constraint(const Field& field, std::size_t index);
  bool read_between(const Field& field, ImpulsiveConstraint& constraint);
  void read_constraint_part(const Field& field, const PartDimensions& dimensions, double* stiffness,
                            double* damping, double* max_impulse);
  void read_simulation(const Field& field);

  // ---- evidence, with the EDR (case_evidence.cpp)

  void read_evidence(const Field& field);
  void read_edr(const Field& field);
  void read_edr_time_zero(const Field& window, EdrEvidence& item);
  bool read_edr_delta_v(const Field& delta_v, EdrEvidence& item);
  std::optional<bool> read_on_off(const Field& field);
  void read_pre_crash(const Field& field, std::vector<EdrPreCrashSample>* samples);
  void for_each_item(MapFields& map, std::string_view key,
                     const std::function<void(const Field&)>& read_item);
  bool expect_item(const Field& field);
  void read_rest(const Field& field, std::vector<RestEvidence>& items);
  void read_mark(const Field& field);
  void read_crush(const Field& field);
  void read_c1_end(const Field& c1_end, bool side_ok, CrushEvidence& item);
  void read_departure(const Field& field);
  void read_scalar(const Field& field, std::vector<ScalarEvidence>& items);

  // ---- the road geometry of the diagram (case_site.cpp)

  void read_site(const Field& field);
  void read_site_features(const Field& field, bool polygons);
  void read_survey(const Field& field);

  // ---- fit (case_fit.cpp)

  void read_uncertain(const Field& item);
  void read_fit(const Field& field);
  void read_posterior(const Field& field);
  void read_run_guards(MapFields& map);
  void read_model_uncertainty(const Field& field);
  std::optional<PriorSpec> read_prior(const Field& field, UnknownKind kind);
  void read_unknown_vehicle(const Field& name_field, const std::string& vehicle_id,
                            UnknownKind kind, UnknownSpec& unknown);
  void read_unknown(const Field& field, std::map<std::string, std::string>& seen,
                    UnknownSpec& unknown);

  Reporter& reporter_;
  const CaseFile& case_file_;  // for the locations of the fields
  Scenario& scenario_;
  FitSpec& fit_;
  SiteGeometry& site_;
  UnitLog& units_written_;  // every quantity as written (tools/case/unit_hints.h)
  // Model path -> file path, each for its whole subtree (file_path): the list items the reader
  // reordered, then the fields read from another key.
  std::map<std::string, std::string> reordered_;
  std::map<std::string, std::string> aliases_;
  bool vehicles_listed_ = false;  // the vehicles section was a list: references can be checked
};

}  // namespace smacfit::case_reading
