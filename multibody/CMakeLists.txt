# kelp_multibody: rod library, chain DAE and the SUNDIALS IDA integrator.
add_library(kelp_multibody
  rod.cpp
  chain_dae.cpp
  loads.cpp
  ida_integrator.cpp
  chain_system.cpp
)
kelp_module(kelp_multibody multibody)
target_link_libraries(kelp_multibody
  PUBLIC Eigen3::Eigen
  PRIVATE kelp_warnings SUNDIALS::ida_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared)
