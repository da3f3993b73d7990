# fsi_common: config, errors, outputs, control channel, MPI bootstrap, participant API, HDF5.
file(GLOB fsi_common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fsi_common STATIC ${fsi_common_sources})
target_include_directories(fsi_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${HDF5_INCLUDE_DIRS})
target_link_libraries(fsi_common PUBLIC MPI::MPI_CXX PkgConfig::ZMQ Eigen3::Eigen
  tomlplusplus::tomlplusplus Threads::Threads ${HDF5_C_LIBRARIES})
if(TARGET fsi_proto)
  target_link_libraries(fsi_common PUBLIC fsi_proto)
endif()
