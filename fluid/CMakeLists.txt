# fsi_fluid: grid, fields, decomposition, halos, BCs, operators, RK3, Poisson/Helmholtz, output.
file(GLOB fsi_fluid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT fsi_fluid_sources)
  return()  # nothing written yet
endif()
add_library(fsi_fluid STATIC ${fsi_fluid_sources})
target_include_directories(fsi_fluid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${HDF5_INCLUDE_DIRS})
target_link_libraries(fsi_fluid PUBLIC MPI::MPI_CXX PkgConfig::FFTW Eigen3::Eigen ${HDF5_C_LIBRARIES})
if(TARGET fsi_common)
  target_link_libraries(fsi_fluid PUBLIC fsi_common)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
  add_executable(fsi-fluid app/main.cpp)
  target_link_libraries(fsi-fluid PRIVATE fsi_fluid)
endif()
