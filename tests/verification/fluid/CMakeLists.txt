# Fluid verification cases (issue 3): one executable, one ctest per case; each writes
# metrics.json under the build tree's verification/fluid/<case>/.
file(GLOB fluid_verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fluid_verify ${fluid_verify_sources})
target_link_libraries(fluid_verify PRIVATE fsi_fluid)

set(fluid_verify_env OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
set(fluid_cfg ${CMAKE_CURRENT_SOURCE_DIR}/../../../configs/verification)
set(fluid_out ${CMAKE_BINARY_DIR}/verification/fluid)

# fluid_verify_case(NAME CASE RANKS TIMEOUT LABELS [--slow])
function(fluid_verify_case name case ranks timeout labels)
  add_test(NAME ${name}
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:fluid_verify>
            ${case} ${fluid_cfg} ${fluid_out}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout}
    ENVIRONMENT "${fluid_verify_env}" PROCESSORS ${ranks})
endfunction()

fluid_verify_case(fluid_verify_tgv tgv 1 60 "verification")
fluid_verify_case(fluid_verify_tgv_128 tgv 1 600 "verification;slow" --slow)
fluid_verify_case(fluid_verify_poiseuille poiseuille 1 60 "verification")
fluid_verify_case(fluid_verify_poiseuille_startup startup 1 60 "verification")
fluid_verify_case(fluid_verify_channel_inout developing 1 60 "verification")
fluid_verify_case(fluid_verify_divergence divergence 1 60 "verification")
fluid_verify_case(fluid_verify_decomposition decomposition 4 120 "verification")
fluid_verify_case(fluid_verify_implicit implicit 1 60 "verification")
# Lid-driven cavity (configs/cavity.toml) to steady state vs Ghia et al. 1982 at Re = 100.
fluid_verify_case(fluid_verify_cavity cavity 1 120 "verification")
# 3D advection: Arnold–Beltrami–Childress flow, second order in all three components.
fluid_verify_case(fluid_verify_abc abc 1 120 "verification")
# Run time against error sweep (tools/plot_fluid_sweep.py plots its fluid_sweep.csv): ~45 s.
fluid_verify_case(fluid_verify_sweep sweep 1 900 "verification;slow")
