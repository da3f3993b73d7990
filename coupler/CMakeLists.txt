# --- fsi_coupling: coupling schemes, accelerations, convergence measures, the in-process
# participant. Self-contained block; the coupler program follows below.
file(GLOB fsi_coupling_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scheme*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/acceleration*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/convergence*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/local_participant.cpp)
if(fsi_coupling_sources)
  add_library(fsi_coupling STATIC ${fsi_coupling_sources})
  target_include_directories(fsi_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(fsi_coupling PUBLIC fsi_common Eigen3::Eigen)
endif()
# --- end fsi_coupling

# --- fsi_coupler (lead): the coupler program's driver and fsi-coupler.
add_library(fsi_coupler STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/coupler_schema.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/phase_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/steady_watch.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/checkpoint_store.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/peer_participant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/launch_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/coupler_driver.cpp)
target_include_directories(fsi_coupler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fsi_coupler PUBLIC fsi_coupling fsi_common)
add_executable(fsi-coupler ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
target_link_libraries(fsi-coupler PRIVATE fsi_coupler)
