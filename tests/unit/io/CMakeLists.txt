# HDF5/XDMF output (common/src/h5_writer.cpp, xdmf.cpp) and the Python tools in tools/.
set(io_mpi_env
  OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)

add_executable(io_unit_tests ${PROJECT_SOURCE_DIR}/tests/lib/mpi_gtest_main.cpp test_h5_writer.cpp test_h5_alloc.cpp test_xdmf.cpp)
target_link_libraries(io_unit_tests PRIVATE fsi_common GTest::gtest)

# Same tests on 1 and 2 ranks: offsets, empty ranks and collective paths differ.
foreach(np 1 2)
  add_test(NAME io_unit_np${np}
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${np} $<TARGET_FILE:io_unit_tests>
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(io_unit_np${np} PROPERTIES LABELS "unit" TIMEOUT 60
    ENVIRONMENT "${io_mpi_env}")
endforeach()

# A small parallel series on 2 ranks, then Python checks of the XML, the dataset references
# and the values against the geometry (ParaView reads exactly these files).
add_executable(io_sample_writer io_sample_writer.cpp)
target_link_libraries(io_sample_writer PRIVATE fsi_common)
set(io_sample_dir ${CMAKE_CURRENT_BINARY_DIR}/sample)
add_test(NAME io_sample_write
  COMMAND ${CMAKE_COMMAND} -E env ${io_mpi_env} sh -c
    "rm -rf '${io_sample_dir}' && mkdir -p '${io_sample_dir}' && \"$0\" --oversubscribe -np 2 \"$1\" '${io_sample_dir}'"
    ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:io_sample_writer>)
set_tests_properties(io_sample_write PROPERTIES LABELS "unit" TIMEOUT 60
  FIXTURES_SETUP io_sample)

add_test(NAME io_xdmf_check
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_xdmf.py ${io_sample_dir})
set_tests_properties(io_xdmf_check PROPERTIES LABELS "unit" TIMEOUT 60
  FIXTURES_REQUIRED io_sample)

add_test(NAME io_tools_check
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_tools.py
    ${PROJECT_SOURCE_DIR}/tools ${io_sample_dir} ${CMAKE_CURRENT_BINARY_DIR}/tools_out)
set_tests_properties(io_tools_check PROPERTIES LABELS "unit" TIMEOUT 120
  FIXTURES_REQUIRED io_sample)

# What ParaView itself reads from the series (Debian python3-paraview). Registered only where
# ParaView's Python module is installed; ./fsi setup does not install it (it is large).
execute_process(COMMAND /usr/bin/python3 -c "import paraview.simple"
  RESULT_VARIABLE io_no_paraview OUTPUT_QUIET ERROR_QUIET)
if(io_no_paraview EQUAL 0)
  add_test(NAME io_paraview_check
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.py ${io_sample_dir})
  set_tests_properties(io_paraview_check PROPERTIES LABELS "unit" TIMEOUT 120
    FIXTURES_REQUIRED io_sample)
else()
  message(STATUS "python3-paraview not found: test io_paraview_check not registered")
endif()
