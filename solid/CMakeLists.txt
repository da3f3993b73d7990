# fsi_solid: bond-based peridynamics (lattice, bonds, PMB material, kernels, integrator,
# contact, markers, decomposition, output) and the fsi-solid program.
file(GLOB fsi_solid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fsi_solid STATIC ${fsi_solid_sources})
target_include_directories(fsi_solid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fsi_solid PUBLIC MPI::MPI_CXX Eigen3::Eigen fsi_common ${HDF5_C_LIBRARIES})
# Bond loops: `omp simd` reductions (no threads, no fast-math) and sqrt without errno so the
# loops vectorise; results stay deterministic (fixed lane order per bond row).
target_compile_options(fsi_solid PRIVATE -fopenmp-simd -fno-math-errno)

add_executable(fsi-solid app/main.cpp)
target_link_libraries(fsi-solid PRIVATE fsi_solid)

# The solid benchmark lives in bench/solid; add it here unless a bench/CMakeLists.txt does.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt AND EXISTS ${PROJECT_SOURCE_DIR}/bench/solid/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench/solid ${CMAKE_BINARY_DIR}/bench/solid)
endif()
