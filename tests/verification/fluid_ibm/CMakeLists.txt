# Immersed-boundary verification (issue 7): Stokes flow through a simple-cubic sphere array;
# one executable, one ctest per case, metrics.json under verification/fluid_ibm/<case>/.
file(GLOB fluid_ibm_verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fluid_ibm_verify ${fluid_ibm_verify_sources})
target_link_libraries(fluid_ibm_verify PRIVATE fsi_fluid)

set(ibm_env OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
function(fluid_ibm_case name case ranks timeout labels)
  add_test(NAME ${name}
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:fluid_ibm_verify>
            ${case} ${CMAKE_SOURCE_DIR}/configs/verification ${CMAKE_BINARY_DIR}/verification/fluid_ibm/${name})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout}
    ENVIRONMENT "${ibm_env}" PROCESSORS ${ranks})
endfunction()

fluid_ibm_case(fluid_ibm_verify_array array 1 300 "verification")
fluid_ibm_case(fluid_ibm_verify_dilute dilute 1 900 "verification;slow")
fluid_ibm_case(fluid_ibm_verify_resolution resolution 1 1800 "verification;slow")
fluid_ibm_case(fluid_ibm_verify_retraction retraction 1 1800 "verification;slow")
