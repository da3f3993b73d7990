# Two-way FSI through the coupler (fsi-fluid's immersed boundary + fsi-rigid / fsi-solid).
add_test(NAME verification_fsi_sphere_array
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sphere_array.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/sphere_array)
set_tests_properties(verification_fsi_sphere_array PROPERTIES LABELS "verification" TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME verification_fsi_oscillating_sphere
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/oscillating_sphere.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/oscillating_sphere)
set_tests_properties(verification_fsi_oscillating_sphere PROPERTIES LABELS "verification" TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME verification_fsi_channel_momentum
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/channel_momentum.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/channel_momentum)
set_tests_properties(verification_fsi_channel_momentum PROPERTIES LABELS "verification" TIMEOUT 300 RUN_SERIAL TRUE)
# Elastic cantilever in a channel: stiffness alone, serial-explicit at ρ_s/ρ_f = 2.5 against
# Euler–Bernoulli, serial-implicit + IQN-ILS at 0.5; the slow one adds the explicit density sweep.
add_test(NAME verification_fsi_cantilever
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cantilever.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/cantilever)
set_tests_properties(verification_fsi_cantilever PROPERTIES LABELS "verification" TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME verification_fsi_cantilever_sweep
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cantilever.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/cantilever_sweep --sweep)
set_tests_properties(verification_fsi_cantilever_sweep PROPERTIES LABELS "verification;slow" TIMEOUT 1800 RUN_SERIAL TRUE)
