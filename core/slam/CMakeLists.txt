# cairn_slam: the cooperative EKF-SLAM core. Plain C++20 + Eigen + nanoflann; no Qt, no VTK.
find_package(nanoflann 1.4 REQUIRED CONFIG PATHS /usr/share/nanoflann/cmake)

add_library(cairn_slam STATIC
  angle.h
  body_motion_model.cpp body_motion_model.h
  carmen_log.cpp carmen_log.h
  chi_square.cpp chi_square.h
  differential_drive_model.cpp differential_drive_model.h
  ekf_slam.cpp ekf_slam.h ekf_slam_options.h
  ekf_state.cpp ekf_state.h
  feature_index.cpp feature_index.h
  feature_kind.h
  internal/ambiguity.cpp internal/ambiguity.h
  internal/association.h
  internal/feature_map.cpp internal/feature_map.h
  internal/feature_record.h
  internal/feature_traits.h
  internal/gating.cpp internal/gating.h
  internal/jcbb_association.cpp internal/jcbb_association.h
  internal/known_ids_association.h
  internal/lost_robot_recovery.cpp internal/lost_robot_recovery.h
  internal/nearest_neighbour_association.cpp internal/nearest_neighbour_association.h
  laser_line_extractor.cpp laser_line_extractor.h
  linearised_observation.h
  line_fit.cpp line_fit.h
  line_model.cpp line_model.h
  line_segment.cpp line_segment.h
  mrclam_dataset.cpp mrclam_dataset.h
  odometry_increment.cpp odometry_increment.h
  plane_boundary.cpp plane_boundary.h
  plane_extractor.cpp plane_extractor.h
  plane_model.cpp plane_model.h
  prior_map.cpp prior_map.h
  range_bearing_model.cpp range_bearing_model.h
  robot_range_bearing_model.cpp robot_range_bearing_model.h
  robot_relative_pose_model.cpp robot_relative_pose_model.h
  slam_observations.h
  slam_snapshot.h
)
# Users include "slam/ekf_slam.h": the folder is part of every include.
target_include_directories(cairn_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_slam PUBLIC Eigen3::Eigen cairn_common PRIVATE nanoflann::nanoflann)
# CARMEN logs come gzipped; without zlib only plain-text logs load (a .gz gets an error message).
find_package(ZLIB)
if(ZLIB_FOUND)
  target_link_libraries(cairn_slam PRIVATE ZLIB::ZLIB)
  target_compile_definitions(cairn_slam PRIVATE CAIRN_HAVE_ZLIB=1)
endif()
target_compile_features(cairn_slam PUBLIC cxx_std_20)
# No -march=native here: Eigen's fixed-size types change alignment with the instruction set,
# so the library and every user must be built with the same flags (a mismatch crashed).
