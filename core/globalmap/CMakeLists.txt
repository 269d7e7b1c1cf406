# cairn_globalmap: the control center's map fusion (issue 17, SPEC §11): moving a local map
# by a rigid transform with its covariance, finding the transform between two local maps
# from their common features, the global map of several coordinators, and frontier
# exploration of the fused grid (cairn_maps' planner). Plain C++20 +
# Eigen; no Qt.
add_library(cairn_globalmap STATIC
  map_transform.cpp map_transform.h
  map_alignment.cpp map_alignment.h
  global_map.cpp global_map.h
  frontier_explorer.cpp frontier_explorer.h
  grid_fusion.cpp grid_fusion.h
)
target_include_directories(cairn_globalmap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_globalmap PUBLIC Eigen3::Eigen cairn_slam cairn_maps cairn_common)
target_compile_features(cairn_globalmap PUBLIC cxx_std_20)
set_target_properties(cairn_globalmap PROPERTIES POSITION_INDEPENDENT_CODE ON AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
