# fsi_rigid: rigid bodies from the solid's shape vocabulary (surface points, prescribed motion,
# the load received) and the fsi-rigid program.
file(GLOB fsi_rigid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fsi_rigid STATIC ${fsi_rigid_sources})
target_include_directories(fsi_rigid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fsi_rigid PUBLIC fsi_solid fsi_common)

add_executable(fsi-rigid app/main.cpp)
target_link_libraries(fsi-rigid PRIVATE fsi_rigid)
