# Unit tests of the coupling schemes, accelerations, the oscillator and the participant rules
# (LocalParticipant).
if(NOT TARGET fsi_coupling)
  return()
endif()
if(NOT TARGET fsi_oscillator)  # until the top level lists oscillator/
  add_subdirectory(${PROJECT_SOURCE_DIR}/oscillator ${CMAKE_BINARY_DIR}/oscillator_from_tests)
endif()
add_executable(test_coupling
  test_oscillator_exact.cpp
  test_acceleration.cpp
  test_scheme_orders.cpp
  test_scheme_stability.cpp
  test_scheme_state.cpp
  test_scheme_pointset.cpp
  test_local_participant.cpp)
target_link_libraries(test_coupling PRIVATE fsi_oscillator fsi_coupling GTest::gtest_main)
gtest_discover_tests(test_coupling
  TEST_PREFIX "coupler."
  PROPERTIES LABELS "unit" TIMEOUT 60
  DISCOVERY_TIMEOUT 30)

add_executable(test_coupling_alloc test_scheme_alloc.cpp)
target_link_libraries(test_coupling_alloc PRIVATE fsi_oscillator fsi_coupling GTest::gtest_main)
gtest_discover_tests(test_coupling_alloc
  TEST_PREFIX "coupler."
  PROPERTIES LABELS "unit" TIMEOUT 60
  DISCOVERY_TIMEOUT 30)

# The coupler program's schedule (fsi_coupler): steady phase ends.
if(TARGET fsi_coupler)
  add_executable(test_coupler_phases test_phase_plan.cpp)
  target_link_libraries(test_coupler_phases PRIVATE fsi_coupler GTest::gtest_main)
  gtest_discover_tests(test_coupler_phases
    TEST_PREFIX "coupler."
    PROPERTIES LABELS "unit" TIMEOUT 60
    DISCOVERY_TIMEOUT 30)
endif()
