# Oscillator verification through the whole runtime (launcher, coupler, two fsi-oscillator
# programs under mpirun). Each script writes metrics.json in its work directory.
foreach(case order subcycling stability launch_modes restart schedule)
  add_test(NAME verification_oscillator_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${case}.py --root ${CMAKE_SOURCE_DIR}
            --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(verification_oscillator_${case} PROPERTIES LABELS "verification" TIMEOUT 300
    RUN_SERIAL TRUE)
endforeach()
