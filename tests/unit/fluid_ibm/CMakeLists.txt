# Immersed boundary kernels (issue 7): delta, markers, forcing, probe; the decomposition test
# runs on 1, 2 and 4 ranks and compares each block with the same problem solved on one rank.
file(GLOB fluid_ibm_unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(fluid_ibm_unit_tests ${fluid_ibm_unit_sources} ${PROJECT_SOURCE_DIR}/tests/lib/mpi_gtest_main.cpp)
target_link_libraries(fluid_ibm_unit_tests PRIVATE fsi_fluid GTest::gtest)
foreach(np 1 2 4)
  add_test(NAME fluid_ibm_unit_np${np}
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${np} $<TARGET_FILE:fluid_ibm_unit_tests>)
  set_tests_properties(fluid_ibm_unit_np${np} PROPERTIES LABELS "unit" TIMEOUT 60 PROCESSORS ${np}
    ENVIRONMENT "OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
