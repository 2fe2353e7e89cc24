file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(weft ${sources})
target_link_libraries(weft PRIVATE weft::farm weft::sim weft::scene weft::collision CLI11::CLI11)
