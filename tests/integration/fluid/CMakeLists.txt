# Fluid driver integration: checkpoint/restart (bitwise on 2 ranks, round-off on 1), blow-up
# guard, dt refusal; and the fsi-fluid command line (--check, blow-up exit).
set(fluid_it_env "OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
set(fluid_cfg_dir ${CMAKE_CURRENT_SOURCE_DIR}/../../../configs/verification)
add_executable(fluid_integration_tests test_restart.cpp ${PROJECT_SOURCE_DIR}/tests/lib/mpi_gtest_main.cpp)
target_link_libraries(fluid_integration_tests PRIVATE fsi_fluid GTest::gtest)
target_compile_definitions(fluid_integration_tests PRIVATE FSI_FLUID_CONFIG_DIR="${fluid_cfg_dir}")
add_test(NAME fluid_restart_blowup
  COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:fluid_integration_tests>)
set_tests_properties(fluid_restart_blowup PROPERTIES LABELS "integration" TIMEOUT 120
  ENVIRONMENT "${fluid_it_env}" PROCESSORS 2)

if(TARGET fsi-fluid)
  add_test(NAME fluid_cli_check_ok
    COMMAND $<TARGET_FILE:fsi-fluid> ${fluid_cfg_dir}/fluid_tgv.toml --check)
  add_test(NAME fluid_cli_check_unknown_key
    COMMAND $<TARGET_FILE:fsi-fluid> ${fluid_cfg_dir}/fluid_tgv.toml --check --set fluid.nuu=1)
  set_tests_properties(fluid_cli_check_unknown_key PROPERTIES
    PASS_REGULAR_EXPRESSION "unknown key 'fluid.nuu' \\(did you mean 'nu'\\?\\)")
  add_test(NAME fluid_cli_blowup_exit
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:fsi-fluid> -DSCENE=${fluid_cfg_dir}/fluid_tgv.toml
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/blowup -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_blowup.cmake)
  set_tests_properties(fluid_cli_check_ok fluid_cli_check_unknown_key fluid_cli_blowup_exit
    PROPERTIES LABELS "integration" TIMEOUT 60 ENVIRONMENT "${fluid_it_env}")
endif()
