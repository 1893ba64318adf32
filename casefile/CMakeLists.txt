# kelp_casefile: schema-driven XML case parser (tinyxml2), --set overrides, format docs.
add_library(kelp_casefile
  schema.cpp
  canopy_layout.cpp
  parser.cpp
  reference.cpp
)
kelp_module(kelp_casefile casefile)
target_link_libraries(kelp_casefile PUBLIC kelp_multibody kelp_sph kelp_coupling Eigen3::Eigen PRIVATE kelp_warnings tinyxml2::tinyxml2)

# Prints the format reference generated from the schema: regenerate docs/FORMAT.md with
#   build/casefile/kelp-format-reference > docs/FORMAT.md
add_executable(kelp-format-reference format_reference_main.cpp)
target_link_libraries(kelp-format-reference PRIVATE kelp_casefile kelp_warnings)
