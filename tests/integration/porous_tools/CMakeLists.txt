# The porous-channel post-processing tools (tools/porous_*.py) on synthetic inputs with known
# answers (plots/summary, the finished-run G0 calibration, the ensemble runner with a stand-in).
add_test(NAME integration_porous_tools
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_porous_tools.py --root ${CMAKE_SOURCE_DIR}
          --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(integration_porous_tools PROPERTIES LABELS "integration" TIMEOUT 120)
# The chain in a real coupled run: channel and medium metrics, the calibration phase, the plots.
add_test(NAME integration_porous_coupled_chain
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/coupled_chain.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/coupled_chain)
set_tests_properties(integration_porous_coupled_chain PROPERTIES LABELS "integration" TIMEOUT 300 RUN_SERIAL TRUE)
# The demo scene (configs/porous_channel.toml, two-way) reduced: medium, channel, phases, fracture,
# removal, restart bitwise in the fracture phase, plots.
add_test(NAME integration_porous_channel_reduced
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/porous_channel.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/porous_channel)
set_tests_properties(integration_porous_channel_reduced PROPERTIES LABELS "integration" TIMEOUT 300 RUN_SERIAL TRUE)
# The run-time estimate printed by ./fsi run (tools/fsi_estimate.py) against a reduced run's windows.
add_test(NAME integration_porous_estimate
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/estimate_check.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/estimate)
set_tests_properties(integration_porous_estimate PROPERTIES LABELS "integration" TIMEOUT 120 RUN_SERIAL TRUE)
# The same with the quasi-static solid (issue 8): mechanisms removed at the start, every window's
# solve converged, restart bitwise.
add_test(NAME integration_porous_channel_reduced_quasi_static
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/porous_channel.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/porous_channel_qs --quasi-static)
set_tests_properties(integration_porous_channel_reduced_quasi_static PROPERTIES LABELS "integration" TIMEOUT 300 RUN_SERIAL TRUE)
# Quasi-static elastic phase, dynamic fracture phase (solid.dynamics as a phase setting).
add_test(NAME integration_porous_channel_reduced_qs_elastic
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/porous_channel.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/porous_channel_qs_elastic --qs-elastic)
set_tests_properties(integration_porous_channel_reduced_qs_elastic PROPERTIES LABELS "integration" TIMEOUT 300 RUN_SERIAL TRUE)
# A rigid phase that ends once the permeability is steady ([[schedule]] steady_metric): the switch
# window against the criterion recomputed from history.csv, the later phases moved forward, and
# restarts before and after the early end bit for bit.
add_test(NAME integration_porous_steady_phase
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/steady_phase.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/steady_phase)
set_tests_properties(integration_porous_steady_phase PROPERTIES LABELS "integration" TIMEOUT 300 RUN_SERIAL TRUE)
