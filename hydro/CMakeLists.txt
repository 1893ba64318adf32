# kelp_hydro: reduced-order hydrodynamics (wave theory, prescribed flow fields, Morison load).
add_library(kelp_hydro
  wave_theory.cpp
  wavemaker.cpp
  wave_analysis.cpp
  flow_field.cpp
  morison_load.cpp
)
kelp_module(kelp_hydro hydro)
target_link_libraries(kelp_hydro PUBLIC kelp_multibody Eigen3::Eigen PRIVATE kelp_warnings)
