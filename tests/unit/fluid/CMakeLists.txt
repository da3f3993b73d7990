file(GLOB fluid_unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(fluid_unit_tests ${fluid_unit_sources} ${PROJECT_SOURCE_DIR}/tests/lib/mpi_gtest_main.cpp)
target_link_libraries(fluid_unit_tests PRIVATE fsi_fluid GTest::gtest)
add_test(NAME fluid_unit COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 1 $<TARGET_FILE:fluid_unit_tests>)
set_tests_properties(fluid_unit PROPERTIES LABELS "unit" TIMEOUT 60
  ENVIRONMENT "OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# The channel diagnostics on 2 ranks (a plane on either side of a block edge; test_channel_diagnostics.cpp).
add_test(NAME fluid_unit_np2 COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:fluid_unit_tests>
         --gtest_filter=ChannelDiagnostics.*)
set_tests_properties(fluid_unit_np2 PROPERTIES LABELS "unit" TIMEOUT 60
  ENVIRONMENT "OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
