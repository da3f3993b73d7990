add_executable(test_solid_unit mpi_gtest_main.cpp test_lattice.cpp test_material.cpp test_dynamics.cpp test_markers.cpp)
target_link_libraries(test_solid_unit PRIVATE fsi_solid GTest::gtest)
set(solid_mpi_env OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo OMPI_ALLOW_RUN_AS_ROOT=1
    OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
add_test(NAME solid_unit COMMAND test_solid_unit WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(solid_unit PROPERTIES LABELS "unit" TIMEOUT 120 ENVIRONMENT "${solid_mpi_env}")
add_test(NAME solid_unit_np2 COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:test_solid_unit>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(solid_unit_np2 PROPERTIES LABELS "unit" TIMEOUT 180 ENVIRONMENT "${solid_mpi_env}")
