# cairn_fusion: pose fusion (issue 16, SPEC §8, App. A): the indirect feedback Kalman
# filter over wheels, gyro, accelerometer, compass and late vision headings. Plain C++20 +
# Eigen; no Qt.
add_library(cairn_fusion STATIC
  fusion_state.h
  error_models.cpp error_models.h
  pose_fusion_options.h
  pose_fusion_filter.cpp pose_fusion_filter.h
  heading_trace.h
  inertial_odometry.cpp inertial_odometry.h
)
target_include_directories(cairn_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# cairn_slam for the motion increment the inertial odometry hands the SLAM filter.
target_link_libraries(cairn_fusion PUBLIC Eigen3::Eigen cairn_common cairn_slam)
target_compile_features(cairn_fusion PUBLIC cxx_std_20)
set_target_properties(cairn_fusion PROPERTIES POSITION_INDEPENDENT_CODE ON AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
