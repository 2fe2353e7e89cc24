# weft_module(NAME DEPS ... [PRIVATE_DEPS ...]): one static library per pipeline stage, weft::NAME,
# built from the .cpp files of its folder.
function(weft_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)  # a header-only stage
    add_library(weft_${name} INTERFACE)
    target_include_directories(weft_${name} INTERFACE ${PROJECT_SOURCE_DIR}/lib)
    target_link_libraries(weft_${name} INTERFACE ${ARG_DEPS})
  else()
    add_library(weft_${name} STATIC ${sources})
    target_include_directories(weft_${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib)
    target_link_libraries(weft_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  endif()
  add_library(weft::${name} ALIAS weft_${name})
endfunction()

# weft_test(MODULE): one GoogleTest binary per module from tests/MODULE/*.cpp, each test its own CTest case.
# Tests get the source dir (scenes, shared data) and the CLI path for end-to-end checks. Their temporary files go
# to build/test_tmp (TEST_TMPDIR, which ::testing::TempDir() reads), so that two build trees never share a folder
# and /tmp does not fill up over many runs.
function(weft_test module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE weft::${module} GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    WEFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WEFT_BINARY="$<TARGET_FILE:weft>")
  add_dependencies(test_${module} weft)
  weft_discover_tests(test_${module} PROPERTIES LABELS module)
endfunction()

# weft_discover_tests(TARGET [PROPERTIES K V ...]): each GoogleTest of TARGET as a CTest case, with temporary files in
# build/test_tmp, and the given CTest properties (RESOURCE_LOCK, say) on each.
function(weft_discover_tests target)
  cmake_parse_arguments(ARG "" "" "PROPERTIES" ${ARGN})
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/test_tmp)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TEST_TMPDIR=${PROJECT_BINARY_DIR}/test_tmp/" ${ARG_PROPERTIES})
endfunction()
