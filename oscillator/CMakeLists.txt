# fsi_oscillator: one mass of the verification oscillator wall-k1-m1-k12-m2-k2-wall as a coupled
# solver (fsi/coupled_solver.hpp), its exact solution, and the in-process participant of the
# scheme unit tests. May be added from tests/unit/coupler before the top level lists this
# directory; the guard keeps the target unique.
if(TARGET fsi_oscillator)
  return()
endif()
add_library(fsi_oscillator STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/exact.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/mass.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/oscillator_solver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/oscillator_participant.cpp)
target_include_directories(fsi_oscillator PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(fsi_oscillator PUBLIC fsi_coupling fsi_common Eigen3::Eigen)

# fsi-oscillator program: the mass served to the coupler (fsi::serve).
add_executable(fsi-oscillator ${CMAKE_CURRENT_LIST_DIR}/app/main.cpp ${CMAKE_CURRENT_LIST_DIR}/app/oscillator_schema.cpp)
target_link_libraries(fsi-oscillator PRIVATE fsi_oscillator fsi_common)
