# Whole-runtime integration tests through the launcher (bad scenes, faults).
foreach(case bad_scenes faults standalone validate signals sockets errors scenes supervisor)
  add_test(NAME integration_runtime_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${case}.py --root ${CMAKE_SOURCE_DIR}
            --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(integration_runtime_${case} PROPERTIES LABELS "integration" TIMEOUT 400 RUN_SERIAL TRUE)
endforeach()
