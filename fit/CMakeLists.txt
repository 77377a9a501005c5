# fit: the simulation wrapped as a residual function against the evidence, and the searches
# (NLopt derivative-free stages, Ceres Levenberg-Marquardt polish and covariance), and the
# posterior sampler.
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED CONFIG)

add_library(smacfit_fit
  fit_spec.cpp
  unknown_kinds.cpp
  parameters.cpp
  residuals.cpp
  cost_memory.cpp
  search.cpp
  polish.cpp
  uncertainty.cpp
  monte_carlo.cpp
  fitter.cpp
  crash3_seed.cpp
  edr.cpp
  parallel_for.cpp
  ensemble_sampler.cpp
  posterior.cpp
)
add_library(smacfit::fit ALIAS smacfit_fit)
if(TARGET NLopt::nlopt_cxx)
  set(SMACFIT_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(SMACFIT_NLOPT_TARGET NLopt::nlopt)
endif()
find_package(Threads REQUIRED)
target_link_libraries(smacfit_fit
  PUBLIC smacfit::core
  PRIVATE Ceres::ceres ${SMACFIT_NLOPT_TARGET} Threads::Threads smacfit_warnings)
