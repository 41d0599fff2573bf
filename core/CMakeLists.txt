target_sources(clogsim_lib PRIVATE settings.cpp experiment_settings.cpp deposit.cpp reinjection.cpp
                                   arch.cpp experiment.cpp run_output.cpp scene_io.cpp
                                   trajectory.cpp)
target_sources(clogsim_lib PRIVATE arch_angles.cpp integrity.cpp kick.cpp)
