find_package(GTest REQUIRED)
include(GoogleTest)

# The tests write their files under a temporary folder of their own build folder (TMPDIR, which
# std::filesystem::temp_directory_path and Python's tempfile read): the Release and the sanitizer
# suites run at once shared /tmp/clogsim_run_resume and cut each other's files.
set(CLOGSIM_TEST_TMP "${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY "${CLOGSIM_TEST_TMP}")

# clogsim_test(NAME SOURCES... [LIBS ...]): one GoogleTest executable registered with CTest.
function(clogsim_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE clogsim_lib ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit ENVIRONMENT "TMPDIR=${CLOGSIM_TEST_TMP}")
endfunction()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(events)
add_subdirectory(py)
