# Integration tests of the transport (common/: control channel, bootstrap, participant API,
# peer links) with a tiny echo participant, in both launch modes. See run_case.sh.
add_executable(transport_echo_participant echo_participant.cpp)
target_link_libraries(transport_echo_participant PRIVATE fsi_common)
add_executable(transport_echo_coupler echo_coupler.cpp)
target_link_libraries(transport_echo_coupler PRIVATE fsi_common)
add_executable(transport_bad_peer bad_peer.cpp)
target_link_libraries(transport_bad_peer PRIVATE fsi_common)

set(fsi_transport_cases mpmd separate kill_participant_mpmd kill_participant_separate
    kill_coupler_mpmd kill_coupler_separate bad_hello standalone
    hang_participant_separate blow_up_separate)
foreach(c ${fsi_transport_cases})
  add_test(NAME integration.transport.${c}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${c} $<TARGET_FILE_DIR:transport_echo_coupler>
            ${MPIEXEC_EXECUTABLE})
  set_tests_properties(integration.transport.${c} PROPERTIES LABELS "integration" TIMEOUT 60
    ENVIRONMENT "OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
