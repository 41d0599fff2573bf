clogsim_test(test_settings test_settings.cpp)
clogsim_test(test_silo_geometry test_silo_geometry.cpp)
clogsim_test(test_kicks_and_streams test_kicks_and_streams.cpp)
clogsim_test(test_placement test_placement.cpp)
clogsim_test(test_arch test_arch.cpp)
clogsim_test(test_clog_rule test_clog_rule.cpp)
clogsim_test(test_cli test_cli.cpp LIBS clogsim_cli)
clogsim_test(test_scene test_scene.cpp LIBS clogsim_cli)
clogsim_test(test_arch_angles test_arch_angles.cpp)
clogsim_test(test_sweep test_sweep.cpp LIBS clogsim_cli)
clogsim_test(test_clog_survival test_clog_survival.cpp LIBS clogsim_cli)
clogsim_test(test_arch_finder test_arch_finder.cpp LIBS clogsim_cli)
target_compile_definitions(test_sweep PRIVATE CLOGSIM_BIN="$<TARGET_FILE:clogsim>"
                           CLOGSIM_SLURM_SCRIPT="${CMAKE_SOURCE_DIR}/tools/slurm-sweep.sh" $<$<BOOL:${CLOGSIM_MPI}>:CLOGSIM_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
add_dependencies(test_sweep clogsim)
clogsim_test(test_trajectory test_trajectory.cpp LIBS clogsim_cli)
# `clogsim movie` and `clogsim snapshot` (tools/py) on tiny runs: frame count and size (ffprobe),
# the refusals (exit 2). Exits 77 (skipped) when ffmpeg/ffprobe or matplotlib are missing.
add_test(NAME draw_commands
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_draw_commands.py $<TARGET_FILE:clogsim>)
set_tests_properties(draw_commands PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300
                                               ENVIRONMENT "TMPDIR=${CLOGSIM_TEST_TMP}")
clogsim_test(test_experiment_resume test_experiment_resume.cpp)
clogsim_test(test_run_resume test_run_resume.cpp LIBS clogsim_cli)
