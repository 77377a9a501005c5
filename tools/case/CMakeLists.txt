# tools/case: a case file read into the engine's and the fitter's data, with every problem
# located (file, line, column, field).
add_library(smacfit_case
  case_document.cpp
  case_reader.cpp
  case_fields.cpp
  case_vehicles.cpp
  case_road.cpp
  case_evidence.cpp
  case_fit.cpp
  case_site.cpp
  case_text_checks.cpp
  case_rules.cpp
  case_summary.cpp
  case_summary_echo.cpp
  case_summary_vehicles.cpp
  case_summary_evidence.cpp
  case_summary_fit.cpp
  input_text.cpp
  unit_system.cpp
  unit_hints.cpp
)
add_library(smacfit::case ALIAS smacfit_case)
target_link_libraries(smacfit_case
  PUBLIC smacfit::fit
  PRIVATE PkgConfig::LIBYAML OpenSSL::Crypto smacfit_warnings)
