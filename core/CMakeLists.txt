# core: the SMAC engine and the CRASH3 estimator. Pure computation: no file I/O, no printing;
# depends on the standard library and Eigen only.
add_library(smacfit_core
  scenario.cpp
  rules.cpp
  rules_vehicle.cpp
  rules_evidence.cpp
  units.cpp
  limits.cpp
  tire.cpp
  terrain.cpp
  joints.cpp
  tire_set.cpp
  trailer.cpp
  stiffness.cpp
  structure.cpp
  crush_summary.cpp
  sim_model.cpp
  simulate.cpp
  wheels.cpp
  contact.cpp
  joint_step.cpp
  steering.cpp
  rest.cpp
  collision.cpp
  broad_phase.cpp
  crash3.cpp
  crash3_case.cpp
  crash3_damage.cpp
  trajectory_analysis.cpp
  warning.cpp
)
add_library(smacfit::core ALIAS smacfit_core)
target_include_directories(smacfit_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smacfit_core PUBLIC Eigen3::Eigen PRIVATE smacfit_warnings)
