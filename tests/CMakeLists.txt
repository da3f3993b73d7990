# Every tests/<kind>/<module>/CMakeLists.txt is picked up; kinds: unit, integration, verification.
# Labels: unit, integration, verification, slow (slow tests are left out of `./fsi test`).
file(GLOB fsi_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*/*)
foreach(d ${fsi_test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
