# io depends on core and dem, and (fluid output) on mesh and fem, which sit below it
# (docs/architecture.md: io on top); never on fluid. HDF5 is public: the HDF5 RAII header
# (io/hdf5_file.hpp) includes <hdf5.h>, and tests read the files back with the HDF5 API.
file(GLOB tumble_io_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tumble_io ${tumble_io_src})
target_include_directories(tumble_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(tumble_io PUBLIC tumble_core tumble_dem tumble_mesh tumble_fem
                                ${HDF5_C_LIBRARIES}
                                PRIVATE tumble_warnings OpenMP::OpenMP_CXX)
