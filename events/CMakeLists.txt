target_sources(clogsim_lib PRIVATE)
target_sources(clogsim_lib PRIVATE collision_rule.cpp)
target_sources(clogsim_lib PRIVATE edmd_settings.cpp event_queue.cpp edmd_engine.cpp
                                   edmd_collisions.cpp edmd_guards.cpp
                                   edmd_setup.cpp edmd_sleep.cpp edmd_interface.cpp
                                   edmd_checkpoint.cpp group_statics.cpp
                                   edmd_pile_check.cpp)
