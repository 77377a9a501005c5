# tools/cli: the `smacfit` command line: one file per command, the outputs it may write, and the
# batch runner.
add_library(smacfit_cli
  cli_support.cpp
  output_files.cpp
  output_targets.cpp
  progress_line.cpp
  check_command.cpp
  simulate_command.cpp
  crash_command.cpp
  report_command.cpp
  fit_run.cpp
  fit_command.cpp
  batch_cases.cpp
  batch_files.cpp
  batch_command.cpp
)
add_library(smacfit::cli ALIAS smacfit_cli)
target_link_libraries(smacfit_cli
  PUBLIC smacfit::report
  PRIVATE smacfit_warnings)

add_executable(smacfit main.cpp)
target_link_libraries(smacfit PRIVATE smacfit::cli CLI11::CLI11 smacfit_warnings)
# build/tools/smacfit, where the README and the scripts run it.
set_target_properties(smacfit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
install(TARGETS smacfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
