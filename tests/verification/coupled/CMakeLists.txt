# fsi-fluid + fsi-solid + fsi-coupler through the launcher (tools/fsi_run.py), and the fluid's
# traction sampler against manufactured fields. Each test writes metrics.json in its work dir.
foreach(case poiseuille_block startup_momentum)
  add_test(NAME verification_coupled_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${case}.py --root ${CMAKE_SOURCE_DIR}
            --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(verification_coupled_${case} PROPERTIES LABELS "verification" TIMEOUT 300
    RUN_SERIAL TRUE)
endforeach()

if(TARGET fsi_fluid)
  add_executable(coupled_traction_sampler traction_sampler.cpp)
  target_link_libraries(coupled_traction_sampler PRIVATE fsi_fluid)
  foreach(np 1 4)
    add_test(NAME verification_coupled_traction_sampler_np${np}
      COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${np} $<TARGET_FILE:coupled_traction_sampler>
              ${CMAKE_CURRENT_BINARY_DIR}/traction_sampler_np${np})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/traction_sampler_np${np})
    set_tests_properties(verification_coupled_traction_sampler_np${np} PROPERTIES LABELS "verification"
      TIMEOUT 60 RUN_SERIAL TRUE
      ENVIRONMENT "OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()

# Bigger grids: label "slow" (not in the default run).
add_test(NAME verification_coupled_poiseuille_block_refinement
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/poiseuille_block_refinement.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/poiseuille_block_refinement)
set_tests_properties(verification_coupled_poiseuille_block_refinement PROPERTIES LABELS "verification;slow"
  TIMEOUT 1800 RUN_SERIAL TRUE)
