# cairn_eval: a run's figures against ground truth and the one report (namespace cairn::eval) —
# trajectory error (ATE/RPE/NEES), the line map against the true walls, landmark error, the
# MRCLAM and CARMEN dataset runners, and the report's JSON writer. Plain C++20 + Eigen, with
# Qt Core for the JSON. Depends on cairn_slam (snapshots, the filter the runners drive);
# cairn_slam does not depend on it.
add_library(cairn_eval STATIC
  trajectory_metrics.cpp trajectory_metrics.h
  trajectory_error.cpp trajectory_error.h
  map_error.cpp map_error.h
  landmark_error.cpp landmark_error.h
  grid_truth.cpp grid_truth.h
  run_report.cpp run_report.h
  mrclam_runner.cpp mrclam_runner.h
  carmen_runner.cpp carmen_runner.h
  aerial_tracking.cpp aerial_tracking.h)
# Users include "eval/run_report.h": the folder is part of every include.
target_include_directories(cairn_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_eval PUBLIC cairn_slam cairn_maps Eigen3::Eigen Qt6::Core)
# The aerial–ground experiment (aerial_tracking) runs the simulator, the inertial odometry and
# the firmware's own controllers (the robots' waypoint and tracking control).
target_link_libraries(cairn_eval PRIVATE cairn_sim cairn_fusion cairn_firmware)
target_compile_features(cairn_eval PUBLIC cxx_std_20)
