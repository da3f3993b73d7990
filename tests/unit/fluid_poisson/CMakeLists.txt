# Unit tests of the fluid pencil decomposition, halos, transposes and FFT Poisson/Helmholtz
# solver, on 1 rank, 2 ranks (2 x 1) and a 2 x 2 decomposition.
set(fluid_poisson_env
  OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)

# The solver's own sources (not the whole fsi_fluid), so these tests build on their own.
set(fluid_poisson_src_dir ${PROJECT_SOURCE_DIR}/fluid/src)
add_library(fluid_poisson_under_test STATIC
  ${fluid_poisson_src_dir}/decomposition.cpp ${fluid_poisson_src_dir}/halo.cpp
  ${fluid_poisson_src_dir}/transpose.cpp ${fluid_poisson_src_dir}/poisson.cpp
  ${fluid_poisson_src_dir}/poisson_spectrum.cpp ${fluid_poisson_src_dir}/poisson_lines.cpp
  ${fluid_poisson_src_dir}/poisson_wisdom.cpp)
target_include_directories(fluid_poisson_under_test PUBLIC
  ${PROJECT_SOURCE_DIR}/fluid/include ${PROJECT_SOURCE_DIR}/common/include)
target_link_libraries(fluid_poisson_under_test PUBLIC MPI::MPI_CXX PkgConfig::FFTW)

add_executable(fluid_poisson_unit_tests ${PROJECT_SOURCE_DIR}/tests/lib/mpi_gtest_main.cpp test_layout.cpp test_poisson.cpp
  test_allocation.cpp)
target_link_libraries(fluid_poisson_unit_tests PRIVATE fluid_poisson_under_test GTest::gtest)

foreach(np 1 2 4)
  add_test(NAME fluid_poisson_unit_np${np}
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${np} $<TARGET_FILE:fluid_poisson_unit_tests>)
  set_tests_properties(fluid_poisson_unit_np${np} PROPERTIES LABELS "unit" TIMEOUT 120
    ENVIRONMENT "${fluid_poisson_env}")
endforeach()

# Benchmark driver of bench/fluid_poisson (run by `./fsi bench fluid_poisson`); defined here
# because bench/ has no CMakeLists.txt of its own yet.
if(NOT TARGET fluid_poisson_bench)
  add_executable(fluid_poisson_bench ${PROJECT_SOURCE_DIR}/bench/fluid_poisson/bench_poisson.cpp)
  target_link_libraries(fluid_poisson_bench PRIVATE fluid_poisson_under_test)
endif()
