# dem depends only on core (DESIGN.md section 1); its settings (dem_settings.hpp) are its own.
file(GLOB_RECURSE tumble_dem_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tumble_dem ${tumble_dem_src})
target_link_libraries(tumble_dem PUBLIC tumble_core OpenMP::OpenMP_CXX
                                 PRIVATE tumble_warnings)
