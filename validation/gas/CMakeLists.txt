# Hard-disk gas validations (issue 5) and the speed benchmark (issue 3); validation/gas/README.md.
add_library(clogsim_gas STATIC hard_disk_gas.cpp)
target_link_libraries(clogsim_gas PUBLIC clogsim_lib)

# gas_eos: compressibility factor from the collision virial against Henderson's equation of state.
add_executable(gas_eos gas_eos.cpp)
target_link_libraries(gas_eos PRIVATE clogsim_gas Boost::program_options)

# gas_haff: homogeneous cooling against Haff's law with Enskog's collision frequency.
add_executable(gas_haff gas_haff.cpp)
target_link_libraries(gas_haff PRIVATE clogsim_gas Boost::program_options)

if(CLOGSIM_TESTS)
  # The full set ("validation", a few minutes) and fast subsets ("unit", a few seconds each).
  add_test(NAME gas_eos COMMAND gas_eos)
  set_tests_properties(gas_eos PROPERTIES LABELS validation TIMEOUT 1800)
  add_test(NAME gas_eos_fast COMMAND gas_eos --phi 0.3 --side 16 --equilibrate 50 --production 400
                                             --blocks 20)
  set_tests_properties(gas_eos_fast PROPERTIES LABELS "validation;unit" TIMEOUT 120)
  add_test(NAME gas_haff COMMAND gas_haff)
  set_tests_properties(gas_haff PROPERTIES LABELS validation TIMEOUT 1800)
  add_test(NAME gas_haff_fast COMMAND gas_haff --fast)
  set_tests_properties(gas_haff_fast PROPERTIES LABELS "validation;unit" TIMEOUT 120)
endif()

# gas_benchmark: events per second of the gas and wall time of the paper's experiment. Not a test
# (no timing assertions); its CTest entry has only the label "benchmark".
if(CLOGSIM_BENCHMARKS)
  find_package(Threads REQUIRED)
  add_executable(gas_benchmark gas_benchmark.cpp)
  target_link_libraries(gas_benchmark PRIVATE clogsim_gas clogsim_box2d Boost::program_options
                                              Threads::Threads)
  # event_profile: events of the experiment by time since the last kick and by awake disks.
  add_executable(event_profile event_profile.cpp)
  target_link_libraries(event_profile PRIVATE clogsim_cli)
  if(CLOGSIM_TESTS)
    add_test(NAME gas_benchmark COMMAND gas_benchmark)
    set_tests_properties(gas_benchmark PROPERTIES LABELS benchmark TIMEOUT 1800)
  endif()
endif()
