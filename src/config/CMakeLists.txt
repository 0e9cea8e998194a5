# config: the case file (TOML, toml++) -> the modules' own settings, validated. It sits above
# the numerical modules: it reads [dem] into dem's settings (dem/dem_settings.hpp), the solver
# tables into solvers::SolverConfig, the DFG channel into mesh::DfgSpec, and the option enums of fem (convection_options.hpp),
# fluid (time_scheme.hpp) and coupling (coupling_options.hpp), header-only enums that need no
# link.
file(GLOB tumble_config_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tumble_config ${tumble_config_src})
target_link_libraries(tumble_config PUBLIC tumble_core tumble_dem tumble_mesh tumble_solvers
                                    PkgConfig::TOMLPP
                                    PRIVATE tumble_warnings)
