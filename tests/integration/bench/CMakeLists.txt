# tools/fsi_bench.py's reporting: median/min/max of the repeats, wall and CPU time, the load.
add_test(NAME integration_bench_reporting
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_reporting.py --root ${CMAKE_SOURCE_DIR}
          --work ${CMAKE_CURRENT_BINARY_DIR}/bench_reporting)
set_tests_properties(integration_bench_reporting PROPERTIES LABELS "integration" TIMEOUT 60)
