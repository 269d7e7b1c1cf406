# Tests of the pose-fusion filter (core/fusion): the App. A models against numeric
# Jacobians, and the filter's gate, feedback and late-measurement history.
cairn_add_test(test_fusion_models SOURCES test_fusion_models.cpp LIBS cairn_fusion)
cairn_add_test(test_pose_fusion_filter SOURCES test_pose_fusion_filter.cpp LIBS cairn_fusion)
# The filter on the simulator's robot (straight run, magnetic zone, late vision); the
# feed from simulator readings to filter inputs is shared with bench_pose_fusion.
cairn_add_test(test_pose_fusion_sim SOURCES test_pose_fusion_sim.cpp sim_fusion_feed.h LIBS cairn_fusion cairn_sim)
# The quad-rotor's drag-aided inertial odometry (issue 18) on the simulator's quad-rotor.
cairn_add_test(test_inertial_odometry SOURCES test_inertial_odometry.cpp LIBS cairn_fusion cairn_sim)
