# Solid verification cases: each program reads configs/verification/solid_<case>.toml, runs the
# physics, writes metrics.json (fsi::Metrics) to its output folder and fails on a missed tolerance.
set(solid_mpi_env OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo OMPI_ALLOW_RUN_AS_ROOT=1
    OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
set(solid_cfg ${PROJECT_SOURCE_DIR}/configs/verification)
set(solid_out ${CMAKE_BINARY_DIR}/verification/solid)

function(solid_verify name)  # name [NP n] [LABELS ...] [TIMEOUT s] [ARGS ...]
  cmake_parse_arguments(V "" "NP;TIMEOUT;TEST;SCENE" "LABELS;ARGS" ${ARGN})
  if(NOT V_NP)
    set(V_NP 1)
  endif()
  if(NOT V_TIMEOUT)
    set(V_TIMEOUT 120)
  endif()
  if(NOT V_TEST)
    set(V_TEST solid_${name})
  endif()
  if(NOT V_SCENE)
    set(V_SCENE ${name})
  endif()
  add_test(NAME ${V_TEST}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${V_NP} $<TARGET_FILE:verify_solid_${name}>
                   ${solid_cfg}/solid_${V_SCENE}.toml ${solid_out}/${V_TEST} ${V_ARGS})
  set_tests_properties(${V_TEST} PROPERTIES LABELS "verification;${V_LABELS}" TIMEOUT ${V_TIMEOUT}
                       ENVIRONMENT "${solid_mpi_env}")
endfunction()

foreach(case energy wave static fracture_energy notch decomposition qs_equilibrium qs_fragments qs_beam qs_notch qs_crack_path)
  add_executable(verify_solid_${case} verify_${case}.cpp)
  target_link_libraries(verify_solid_${case} PRIVATE fsi_solid)
endforeach()

solid_verify(energy TIMEOUT 120)
solid_verify(wave TIMEOUT 120)
# Run time against error: Δ_s and m sweep (bench/RESULTS.md, tools/plot_solid_sweep.py).
solid_verify(wave TEST solid_wave_sweep LABELS slow TIMEOUT 3000
             ARGS --set verify.resolutions=[4,6,8,12,16] --set verify.horizon_factors=[3.0,4.0]
                  --set verify.check_monotone=false)
solid_verify(wave TEST solid_wave_sweep_nocorr LABELS slow TIMEOUT 3000
             ARGS --set verify.resolutions=[4,6,8,12,16] --set solid.surface_correction=false
                  --set verify.tolerance=0.12)
solid_verify(static TIMEOUT 180)
solid_verify(fracture_energy TIMEOUT 60)
solid_verify(fracture_energy TEST solid_fracture_energy_np3 NP 3 TIMEOUT 60)
solid_verify(notch TIMEOUT 120)
foreach(np 2 3 4)
  solid_verify(decomposition TEST solid_decomposition_np${np} NP ${np} TIMEOUT 180)
endforeach()
# Quasi-static solid (issue 8): equals the damped-dynamic equilibrium, convergence, decomposition.
solid_verify(qs_equilibrium TEST solid_qs_block SCENE qs_block TIMEOUT 120)
solid_verify(qs_equilibrium TEST solid_qs_cantilever SCENE qs_cantilever TIMEOUT 180)
# Contact in the Newton–CG operator: the cantilever resting on a wall (without the contact
# stiffness in the operator, solid.quasi_static.contact_tangent = false, Newton diverges here).
solid_verify(qs_equilibrium TEST solid_qs_contact SCENE qs_contact TIMEOUT 180)
solid_verify(qs_equilibrium TEST solid_qs_contact_np2 SCENE qs_contact NP 2 TIMEOUT 180)
solid_verify(qs_equilibrium TEST solid_qs_block_np2 SCENE qs_block NP 2 TIMEOUT 180)
solid_verify(qs_equilibrium TEST solid_qs_block_np3 SCENE qs_block NP 3 TIMEOUT 180)
solid_verify(qs_fragments TEST solid_qs_fragments SCENE qs_fragments TIMEOUT 60)
solid_verify(qs_fragments TEST solid_qs_fragments_np3 SCENE qs_fragments NP 3 TIMEOUT 90)
# The same cut handed to dynamic stepping: nothing removed, the fragments move under their load.
solid_verify(qs_fragments TEST solid_qs_fragments_dynamic SCENE qs_fragments TIMEOUT 60
             ARGS --set solid.quasi_static.fragments=dynamic)
solid_verify(qs_fragments TEST solid_qs_fragments_dynamic_np2 SCENE qs_fragments NP 2 TIMEOUT 90
             ARGS --set solid.quasi_static.fragments=dynamic)
solid_verify(qs_beam TEST solid_qs_beam SCENE qs_beam TIMEOUT 180)
solid_verify(qs_notch TEST solid_qs_notch SCENE qs_notch TIMEOUT 120)
# Breaking order and crack paths: the default order against the dynamic run at Δ = 1 mm; the
# slow case runs both orders at Δ = 1 and 0.5 mm (resolution independence; bench/RESULTS.md).
solid_verify(qs_crack_path TEST solid_qs_crack_path SCENE qs_crack_path TIMEOUT 180
             ARGS --set "verify.orders=[\"all\"]")
solid_verify(qs_crack_path TEST solid_qs_crack_path_two_resolutions SCENE qs_crack_path LABELS slow TIMEOUT 3000
             ARGS --set verify.spacings=[1e-3,5e-4])
# The quasi-static solid in the coupled loop (fsi-fluid + fsi-solid + fsi-coupler through the
# launcher): explicit and implicit windows, restart from a checkpoint bit for bit.
add_test(NAME solid_qs_coupled_restart
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/coupled_quasi_static.py --root ${PROJECT_SOURCE_DIR}
                 --bin ${CMAKE_BINARY_DIR}/bin --work ${solid_out}/solid_qs_coupled_restart)
set_tests_properties(solid_qs_coupled_restart PROPERTIES LABELS "verification;integration" TIMEOUT 300 RUN_SERIAL TRUE)
