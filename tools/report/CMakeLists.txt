# tools/report: what a run produced, as the JSON result, text, Markdown, HTML with its SVG
# diagrams, and CSV; and a saved result read back as hostile input.
add_library(smacfit_report
  text_format.cpp
  results_json.cpp
  crash_report.cpp
  fit_report.cpp
  quantity_text.cpp
  case_json.cpp
  crash_page.cpp
  simulation_report.cpp
  warning_text.cpp
  trace_csv.cpp
  finite_guard.cpp
  report_data.cpp
  scene_svg.cpp
  scene_svg_data.cpp
  scene_svg_layout.cpp
  scene_svg_vehicles.cpp
  scene_svg_frame.cpp
  scene_svg_labels.cpp
  label_placement.cpp
  html_report.cpp
  edr_report.cpp
  result_checks.cpp
  posterior_report.cpp
  batch_summary.cpp
)
add_library(smacfit::report ALIAS smacfit_report)
target_link_libraries(smacfit_report
  PUBLIC smacfit::case nlohmann_json::nlohmann_json
  PRIVATE smacfit_warnings)
target_compile_definitions(smacfit_report PRIVATE SMACFIT_VERSION="${PROJECT_VERSION}")

# The HTML report's stylesheet and scripts (report_plots.js: the histograms and the posterior's
# plots, which report.js draws with) are embedded into the program as string constants,
# so that the page it writes is one self-contained file.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report.css SMACFIT_REPORT_CSS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report.js SMACFIT_REPORT_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report_plots.js SMACFIT_REPORT_PLOTS_JS)
configure_file(report_assets.h.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/tools/report/report_assets.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/report.css ${CMAKE_CURRENT_SOURCE_DIR}/report.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report_plots.js)
target_include_directories(smacfit_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
