# --- fsi_coupling (helper "schemes"): coupling schemes, accelerations, convergence measures,
# exact oscillator solution. Self-contained block; the coupler program follows below.
file(GLOB fsi_coupling_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scheme*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/acceleration*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/convergence*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/oscillator_exact*.cpp)
if(fsi_coupling_sources)
  add_library(fsi_coupling STATIC ${fsi_coupling_sources})
  target_include_directories(fsi_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(fsi_coupling PUBLIC fsi_common Eigen3::Eigen)
endif()
# --- end fsi_coupling
