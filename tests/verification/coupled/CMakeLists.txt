# fsi-fluid + fsi-solid + fsi-coupler through the launcher (tools/fsi_run.py). Each script writes
# metrics.json in its work directory.
foreach(case poiseuille_block)
  add_test(NAME verification_coupled_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${case}.py --root ${CMAKE_SOURCE_DIR}
            --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(verification_coupled_${case} PROPERTIES LABELS "verification" TIMEOUT 300
    RUN_SERIAL TRUE)
endforeach()
