// Unit conversion: every accepted unit against SI values computed independently from the
// exact definitions (1 in = 0.0254 m, 1 ft = 0.3048 m, 1 lb = 0.45359237 kg,
// 1 lbf = 4.4482216152605 N, 1 mile = 1609.344 m), written here as literals.
#include "core/units.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace smacfit {
namespace {

// Parses `text` for `dimension` and expects success with `expected_si` (relative 1e-12).
void expect_si(const std::string& text, Dimension dimension, double expected_si) {
  const QuantityResult result = parse_quantity(text, dimension);
  ASSERT_TRUE(result.value_si.has_value())
      << text << ": " << (result.problem ? result.problem->message : "");
  EXPECT_FALSE(result.problem) << text;
  EXPECT_NEAR(*result.value_si, expected_si, 1e-12 * std::max(1.0, std::abs(expected_si))) << text;
}

std::string expect_error(const std::string& text, Dimension dimension) {
  const QuantityResult result = parse_quantity(text, dimension);
  EXPECT_FALSE(result.value_si.has_value()) << text;
  EXPECT_TRUE(result.problem) << text;
  if (!result.problem) return "";
  EXPECT_EQ(result.problem->kind, ProblemKind::Input) << text;
  EXPECT_TRUE(result.problem->field.empty()) << text;
  EXPECT_FALSE(result.problem->message.empty()) << text;
  return result.problem->message;
}

TEST(Units, Length) {
  expect_si("2 m", Dimension::Length, 2.0);
  expect_si("250 cm", Dimension::Length, 2.5);
  expect_si("1250 mm", Dimension::Length, 1.25);
  expect_si("0.5 km", Dimension::Length, 500.0);
  expect_si("10 in", Dimension::Length, 0.254);
  expect_si("15.2 ft", Dimension::Length, 4.63296);
}

TEST(Units, Mass) {
  expect_si("2096 kg", Dimension::Mass, 2096.0);
  expect_si("4621 lb", Dimension::Mass, 2096.05034177);
  expect_si("1 lb", Dimension::Mass, 0.45359237);
  expect_si("3500 lbs", Dimension::Mass, 1587.573295);
}

TEST(Units, Speed) {
  expect_si("12 m/s", Dimension::Speed, 12.0);
  expect_si("36 km/h", Dimension::Speed, 10.0);
  expect_si("35 mph", Dimension::Speed, 15.6464);
  expect_si("10 ft/s", Dimension::Speed, 3.048);
  expect_si("100 in/s", Dimension::Speed, 2.54);
  expect_si("35 mi/h", Dimension::Speed, 15.6464);
  expect_si("36 kph", Dimension::Speed, 10.0);
}

TEST(Units, Force) {
  expect_si("3 N", Dimension::Force, 3.0);
  expect_si("2.5 kN", Dimension::Force, 2500.0);
  expect_si("1 lbf", Dimension::Force, 4.4482216152605);
  expect_si("10 lb", Dimension::Force, 44.482216152605);  // lb is lbf where a force is expected
  expect_si("10 lbs", Dimension::Force, 44.482216152605);
}

TEST(Units, AngleAndAngularRate) {
  expect_si("180 deg", Dimension::Angle, 3.14159265358979323846);
  expect_si("0.3 rad", Dimension::Angle, 0.3);
  expect_si("90 deg/s", Dimension::AngularRate, 1.5707963267948966);
  expect_si("2 rad/s", Dimension::AngularRate, 2.0);
}

TEST(Units, Time) {
  expect_si("1.5 s", Dimension::Time, 1.5);
  expect_si("5 ms", Dimension::Time, 0.005);
}

TEST(Units, YawInertia) {
  expect_si("5054 kg m^2", Dimension::YawInertia, 5054.0);
  expect_si("5054 kg*m^2", Dimension::YawInertia, 5054.0);
  expect_si("5054 kg m2", Dimension::YawInertia, 5054.0);
  expect_si("1 lb ft s^2", Dimension::YawInertia, 1.3558179483314003);  // lbf ft s^2 = slug ft^2
  expect_si("1 lb in s^2", Dimension::YawInertia, 0.11298482902761668);
  expect_si("3000 lb ft s^2", Dimension::YawInertia, 4067.453844994201);
}

TEST(Units, CorneringStiffness) {
  expect_si("40000 N/rad", Dimension::CorneringStiffness, 40000.0);
  expect_si("1 N/deg", Dimension::CorneringStiffness, 57.29577951308232);
  expect_si("8600 lb/rad", Dimension::CorneringStiffness, 38254.70589124029);
  expect_si("1 lb/deg", Dimension::CorneringStiffness, 254.8643248932925);
}

TEST(Units, ForcePerLength) {
  expect_si("624 N/m", Dimension::ForcePerLength, 624.0);
  expect_si("624 N/cm", Dimension::ForcePerLength, 62400.0);
  expect_si("1 lb/in", Dimension::ForcePerLength, 175.12683524647636);
}

TEST(Units, ForcePerArea) {
  expect_si("5 N/m^2", Dimension::ForcePerArea, 5.0);
  expect_si("23 N/cm^2", Dimension::ForcePerArea, 230000.0);
  expect_si("100 lb/in^2", Dimension::ForcePerArea, 689475.7293168361);
}

TEST(Units, InverseSpeed) {
  expect_si("0.01 s/m", Dimension::InverseSpeed, 0.01);
  expect_si("1 s/in", Dimension::InverseSpeed, 39.37007874015748);
  expect_si("1 s/ft", Dimension::InverseSpeed, 3.280839895013123);
}

TEST(Units, InverseLength) {
  expect_si("2 1/m", Dimension::InverseLength, 2.0);
  expect_si("1 1/cm", Dimension::InverseLength, 100.0);
  expect_si("1.7547e-3 1/in", Dimension::InverseLength, 0.06908267716535433);
}

TEST(Units, InverseArea) {
  expect_si("2 1/m^2", Dimension::InverseArea, 2.0);
  expect_si("1 1/cm^2", Dimension::InverseArea, 10000.0);
  expect_si("1 1/in^2", Dimension::InverseArea, 1550.0031000062002);
}

TEST(Units, Torque) {
  expect_si("113 N m", Dimension::Torque, 113.0);
  expect_si("113 N*m", Dimension::Torque, 113.0);
  expect_si("113 Nm", Dimension::Torque, 113.0);
  expect_si("2 kN m", Dimension::Torque, 2000.0);
  expect_si("1 lb in", Dimension::Torque, 0.11298482902761668);
  expect_si("1 lbf in", Dimension::Torque, 0.11298482902761668);
  expect_si("1000 lb in", Dimension::Torque, 112.98482902761668);
  expect_si("1 lb ft", Dimension::Torque, 1.3558179483314003);
  expect_si("1 lbf ft", Dimension::Torque, 1.3558179483314003);
}

TEST(Units, Damping) {
  expect_si("500 N s/m", Dimension::Damping, 500.0);
  expect_si("500 N*s/m", Dimension::Damping, 500.0);
  expect_si("3 kN s/m", Dimension::Damping, 3000.0);
  expect_si("1 lb s/in", Dimension::Damping, 175.12683524647636);
  expect_si("1 lbf s/in", Dimension::Damping, 175.12683524647636);
  expect_si("1 lb s/ft", Dimension::Damping, 14.593902937206362);
  expect_si("1 lbf s/ft", Dimension::Damping, 14.593902937206362);
}

TEST(Units, RotationalStiffness) {
  expect_si("5000 N m/rad", Dimension::RotationalStiffness, 5000.0);
  expect_si("1 N m/deg", Dimension::RotationalStiffness, 57.29577951308232);
  expect_si("4 kN m/rad", Dimension::RotationalStiffness, 4000.0);
  expect_si("1 lb in/rad", Dimension::RotationalStiffness, 0.11298482902761668);
  expect_si("1 lbf in/rad", Dimension::RotationalStiffness, 0.11298482902761668);
  expect_si("1 lb ft/rad", Dimension::RotationalStiffness, 1.3558179483314003);
  expect_si("2000 lbf ft/rad", Dimension::RotationalStiffness, 2711.635896662801);
  expect_si("1 lb in/deg", Dimension::RotationalStiffness, 6.473553852289629);
}

TEST(Units, RotationalDamping) {
  expect_si("300 N m s/rad", Dimension::RotationalDamping, 300.0);
  expect_si("1 lb in s/rad", Dimension::RotationalDamping, 0.11298482902761668);
  expect_si("1 lb ft s/rad", Dimension::RotationalDamping, 1.3558179483314003);
}

TEST(Units, Impulse) {
  expect_si("8000 N s", Dimension::Impulse, 8000.0);
  expect_si("8 kN s", Dimension::Impulse, 8000.0);
  expect_si("1 lb s", Dimension::Impulse, 4.4482216152605);  // lb is lbf in an impulse
  expect_si("1 lbf s", Dimension::Impulse, 4.4482216152605);
}

TEST(Units, AngularImpulse) {
  expect_si("2500 N m s", Dimension::AngularImpulse, 2500.0);
  expect_si("2.5 kN m s", Dimension::AngularImpulse, 2500.0);
  expect_si("1 lb in s", Dimension::AngularImpulse, 0.11298482902761668);
  expect_si("1 lbf in s", Dimension::AngularImpulse, 0.11298482902761668);
  expect_si("1 lb ft s", Dimension::AngularImpulse, 1.3558179483314003);
  expect_si("1 lbf ft s", Dimension::AngularImpulse, 1.3558179483314003);
}

TEST(Units, Frequency) {
  expect_si("1.2 Hz", Dimension::Frequency, 1.2);
  expect_si("1.2Hz", Dimension::Frequency, 1.2);
}

// An energy is no case field's dimension; the CRASH3 checks carry one (crush energy, kinetic-energy
// loss), shown in kJ or ft-lb.
TEST(Units, Energy) {
  expect_si("52 kJ", Dimension::Energy, 52000.0);
  expect_si("1 ft-lb", Dimension::Energy, 1.3558179483314003);
  expect_si("1 ft lbf", Dimension::Energy, 1.3558179483314003);
  EXPECT_EQ(display_unit(Dimension::Energy), "J");
  EXPECT_EQ(dimension_name(Dimension::Energy), "energy (J)");
  const ShownUnit ft_lb = shown_unit(Dimension::Energy, UnitSystem::Us);
  EXPECT_EQ(ft_lb.name, "ft-lb");
  EXPECT_NEAR(1.3558179483314003 * ft_lb.per_si, 1.0, 1e-12);
  EXPECT_EQ(shown_unit(Dimension::Energy, UnitSystem::Si).name, "J");
}

TEST(Units, DimensionlessTakesNoUnit) {
  expect_si("0.75", Dimension::Dimensionless, 0.75);
  const std::string error = expect_error("0.75 m", Dimension::Dimensionless);
  EXPECT_NE(error.find("dimensionless"), std::string::npos) << error;
}

TEST(Units, SpacingAndNumberForms) {
  expect_si("35mph", Dimension::Speed, 15.6464);
  expect_si("  35   mph  ", Dimension::Speed, 15.6464);
  expect_si("-5 lb", Dimension::Mass, -2.26796185);
  expect_si("+2 m", Dimension::Length, 2.0);
  expect_si("1e3 mm", Dimension::Length, 1.0);
  expect_si(".5 ft", Dimension::Length, 0.1524);
  expect_si("5054 kg * m^2", Dimension::YawInertia, 5054.0);
}

TEST(Units, PlainNumbersAreSiExceptAngles) {
  EXPECT_DOUBLE_EQ(plain_to_si(Dimension::Length, 2.5), 2.5);
  EXPECT_DOUBLE_EQ(plain_to_si(Dimension::Mass, 1500), 1500);
  EXPECT_DOUBLE_EQ(plain_to_si(Dimension::Speed, 10), 10);
  EXPECT_DOUBLE_EQ(plain_to_si(Dimension::ForcePerArea, 7e5), 7e5);
  EXPECT_DOUBLE_EQ(plain_to_si(Dimension::Dimensionless, 0.3), 0.3);
  EXPECT_NEAR(plain_to_si(Dimension::Angle, 60), 1.0471975511965976, 1e-15);
  EXPECT_NEAR(plain_to_si(Dimension::AngularRate, -90), -1.5707963267948966, 1e-15);
  EXPECT_NEAR(si_to_display(Dimension::Angle, 1.0471975511965976), 60.0, 1e-12);
  EXPECT_NEAR(si_to_display(Dimension::AngularRate, 3.14159265358979323846), 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(si_to_display(Dimension::Length, 4.2), 4.2);
}

TEST(Units, WrongDimensionNamesExpectedDimensionAndAcceptedUnits) {
  const std::string error = expect_error("35 kg", Dimension::Speed);
  EXPECT_NE(error.find("speed (m/s)"), std::string::npos) << error;
  EXPECT_NE(error.find("mass"), std::string::npos) << error;
  EXPECT_NE(error.find("m/s, km/h"), std::string::npos) << error;
  EXPECT_NE(error.find("mph"), std::string::npos) << error;

  const std::string angle_error = expect_error("3 m/s", Dimension::Angle);
  EXPECT_NE(angle_error.find("angle"), std::string::npos) << angle_error;
  EXPECT_NE(angle_error.find("deg"), std::string::npos) << angle_error;

  expect_error("100 N/cm", Dimension::ForcePerArea);
  expect_error("100 lb/in^2", Dimension::ForcePerLength);
  expect_error("8600 lb", Dimension::CorneringStiffness);
  expect_error("1 N", Dimension::Mass);
  // The moment-like dimensions are told apart by their units.
  const std::string torque_error = expect_error("100 N m/rad", Dimension::Torque);
  EXPECT_NE(torque_error.find("torque (N m)"), std::string::npos) << torque_error;
  EXPECT_NE(torque_error.find("rotational stiffness"), std::string::npos) << torque_error;
  expect_error("100 N m", Dimension::AngularImpulse);
  expect_error("100 N m s", Dimension::RotationalDamping);
  expect_error("100 N s", Dimension::Damping);
  expect_error("100 N s/m", Dimension::Impulse);
  expect_error("100 N/m", Dimension::RotationalStiffness);
}

TEST(Units, MalformedStrings) {
  const std::string no_unit = expect_error("35", Dimension::Speed);
  EXPECT_NE(no_unit.find("no unit"), std::string::npos) << no_unit;
  const std::string no_number = expect_error("mph", Dimension::Speed);
  EXPECT_NE(no_number.find("number"), std::string::npos) << no_number;
  const std::string unknown = expect_error("35 parsecs", Dimension::Length);
  EXPECT_NE(unknown.find("parsecs"), std::string::npos) << unknown;
  expect_error("3e", Dimension::Length);
  expect_error("", Dimension::Length);
  expect_error("nan m", Dimension::Length);
  expect_error("inf mph", Dimension::Speed);
  expect_error("++3 m", Dimension::Length);
  expect_error("3 m m", Dimension::Length);
}

TEST(Units, LookupHelpers) {
  EXPECT_EQ(unit_factor(Dimension::Length, "ft"), 0.3048);
  EXPECT_FALSE(unit_factor(Dimension::Length, "kg").has_value());
  EXPECT_EQ(display_unit(Dimension::Mass), "kg");
  EXPECT_EQ(display_unit(Dimension::Angle), "deg");
  EXPECT_EQ(display_unit(Dimension::AngularRate), "deg/s");
  EXPECT_EQ(display_unit(Dimension::ForcePerArea), "N/m^2");
  EXPECT_EQ(display_unit(Dimension::Dimensionless), "");
  EXPECT_EQ(dimension_name(Dimension::Length), "length (m)");
  const auto units = accepted_units(Dimension::YawInertia);
  for (const char* unit : {"kg m^2", "kg*m^2", "kg m2", "lb ft s^2", "lb in s^2"}) {
    EXPECT_NE(std::find(units.begin(), units.end(), unit), units.end()) << unit;
  }
  EXPECT_TRUE(accepted_units(Dimension::Dimensionless).empty());
  EXPECT_EQ(display_unit(Dimension::Torque), "N m");
  EXPECT_EQ(display_unit(Dimension::Damping), "N s/m");
  EXPECT_EQ(display_unit(Dimension::RotationalStiffness), "N m/rad");
  EXPECT_EQ(display_unit(Dimension::RotationalDamping), "N m s/rad");
  EXPECT_EQ(display_unit(Dimension::Impulse), "N s");
  EXPECT_EQ(display_unit(Dimension::AngularImpulse), "N m s");
  EXPECT_EQ(display_unit(Dimension::Frequency), "Hz");
  EXPECT_EQ(dimension_name(Dimension::Impulse), "impulse (N s)");
  const auto torque_units = accepted_units(Dimension::Torque);
  for (const char* unit : {"N m", "N*m", "Nm", "kN m", "lb in", "lbf ft"}) {
    EXPECT_NE(std::find(torque_units.begin(), torque_units.end(), unit), torque_units.end())
        << unit;
  }
}

TEST(Units, ShownUnitsOfEachSystem) {
  EXPECT_FALSE(unit_system_named("US").has_value());
  EXPECT_EQ(unit_system_named("us"), UnitSystem::Us);
  EXPECT_EQ(unit_system_name(UnitSystem::Si), "si");
  const ShownUnit mph = shown_unit(Dimension::Speed, UnitSystem::Us);
  EXPECT_EQ(mph.name, "mph");
  EXPECT_NEAR(15.6464 * mph.per_si, 35.0, 1e-12);
  EXPECT_EQ(shown_unit(Dimension::Length, UnitSystem::Us).name, "ft");
  EXPECT_NEAR(4.63296 * shown_unit(Dimension::Length, UnitSystem::Us).per_si, 15.2, 1e-12);
  EXPECT_NEAR(0.45359237 * shown_unit(Dimension::Mass, UnitSystem::Us).per_si, 1.0, 1e-12);
  EXPECT_NEAR(44.482216152605 * shown_unit(Dimension::Force, UnitSystem::Us).per_si, 10.0, 1e-12);
  const ShownUnit a = shown_unit(Dimension::ForcePerLength, UnitSystem::Us);
  EXPECT_EQ(a.name, "lbf/in");
  EXPECT_NEAR(175.12683524647636 * a.per_si, 1.0, 1e-12);
  EXPECT_EQ(shown_unit(Dimension::ForcePerArea, UnitSystem::Us).name, "lbf/in^2");
  EXPECT_EQ(shown_unit(Dimension::Angle, UnitSystem::Us).name, "deg");
  EXPECT_EQ(shown_unit(Dimension::Speed, UnitSystem::Si).name, "m/s");
  EXPECT_EQ(shown_unit(Dimension::Speed, UnitSystem::Si).per_si, 1.0);
  EXPECT_EQ(shown_crush_unit(UnitSystem::Us).name, "in");
  EXPECT_NEAR(0.254 * shown_crush_unit(UnitSystem::Us).per_si, 10.0, 1e-12);
}

// Was: "-0.00" and "-0" printed for a negative zero or a value that rounds to zero (`crash
// --restitution -0`: "restitution e = -0.00"; `check` of `x: -0`: "x -0 m"). The one formatter
// of fixed decimals and the messages' number drop the sign of what shows as zero, and only that.
TEST(Units, ANumberThatShowsAsZeroHasNoSign) {
  EXPECT_EQ(fixed_text(-0.0, 2), "0.00");
  EXPECT_EQ(fixed_text(-0.004, 2), "0.00");
  EXPECT_EQ(fixed_text(-0.4, 0), "0");
  EXPECT_EQ(fixed_text(-0.006, 2), "-0.01");
  EXPECT_EQ(fixed_text(8.8049, 2), "8.80");
  EXPECT_EQ(fixed_text(-12.5, 1), "-12.5");
  EXPECT_EQ(number_text(-0.0), "0");
  EXPECT_EQ(number_text(-1e-7), "-1e-07");
  EXPECT_EQ(number_text(-2.5), "-2.5");
}

}  // namespace
}  // namespace smacfit
