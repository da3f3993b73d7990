# One benchmark per folder: bench/NAME/{CMakeLists.txt, run.sh}; `./fsi bench NAME` runs run.sh.
file(GLOB fsi_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${fsi_bench_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
