add_library(weft_core INTERFACE)
add_library(weft::core ALIAS weft_core)
target_include_directories(weft_core INTERFACE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(weft_core INTERFACE Eigen3::Eigen)
