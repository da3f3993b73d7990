# ./fsi setup on a fresh machine, with stand-ins for dpkg-query and apt-get (nothing is installed).
add_test(NAME integration_setup_fresh_machine
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fresh_machine.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/fresh_machine)
set_tests_properties(integration_setup_fresh_machine PROPERTIES LABELS "integration" TIMEOUT 120)
