# fsi_oscillator: one mass of the verification oscillator wall-k1-m1-k12-m2-k2-wall as a coupling
# participant (helper "schemes"). May be added from tests/unit/coupler before the top level lists
# this directory; the guard keeps the target unique.
if(TARGET fsi_oscillator)
  return()
endif()
add_library(fsi_oscillator STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/mass.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/oscillator_participant.cpp)
target_include_directories(fsi_oscillator PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(fsi_oscillator PUBLIC fsi_coupling)

# fsi-oscillator program (lead): the mass behind the transport's participant API.
# (guarded by "schemes" so that a tree without app/ still configures)
if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/app/main.cpp)
  add_executable(fsi-oscillator ${CMAKE_CURRENT_LIST_DIR}/app/main.cpp ${CMAKE_CURRENT_LIST_DIR}/app/oscillator_schema.cpp)
  target_link_libraries(fsi-oscillator PRIVATE fsi_oscillator fsi_common)
endif()
