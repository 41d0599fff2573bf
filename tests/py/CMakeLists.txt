# The Python analysis commands (tools/py: clogsim analyze, clogsim crosscheck) on synthetic sweep
# folders. They need python3 with numpy, scipy and matplotlib (Debian's python3-numpy,
# python3-scipy, python3-matplotlib; a python3 earlier on PATH without them hands over to
# /usr/bin/python3). One CTest test per test class, so that they run in parallel; the classes are
# read from the file, so that a new one cannot be left out (EgressTest and IniTest once were).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis.py analysis_classes
     REGEX "^class [A-Za-z0-9_]+\\((unittest\\.)?TestCase\\)")
list(TRANSFORM analysis_classes REPLACE "^class ([A-Za-z0-9_]+)\\(.*$" "\\1")
if(NOT analysis_classes)
  message(FATAL_ERROR "no unittest.TestCase class found in tests/py/test_analysis.py")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis.py)
foreach(case ${analysis_classes})
  add_test(NAME py_analysis_${case}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis.py -v ${case})
  set_tests_properties(py_analysis_${case} PROPERTIES LABELS unit TIMEOUT 600
                       ENVIRONMENT "CLOGSIM_TEST_BINARY=$<TARGET_FILE:clogsim>;MPLBACKEND=Agg")
endforeach()
# tools/py/pile_statics.py (the joint static test of a resting pile) on known scenes.
add_test(NAME py_pile_statics COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_pile_statics.py -v)
set_tests_properties(py_pile_statics PROPERTIES LABELS unit TIMEOUT 120)
# tools/py/clog_statics.py (the least residual forces of a clogged state) on known scenes.
add_test(NAME py_clog_statics COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_clog_statics.py -v)
set_tests_properties(py_clog_statics PROPERTIES LABELS unit TIMEOUT 120)
