# cairn_slam: the cooperative EKF-SLAM core. Plain C++20 + Eigen + nanoflann; no Qt, no VTK.
find_package(nanoflann 1.4 REQUIRED CONFIG PATHS /usr/share/nanoflann/cmake)

add_library(cairn_slam STATIC
  Angle.h
  CarmenLog.cpp CarmenLog.h
  CarmenRunner.cpp CarmenRunner.h
  ChiSquare.cpp ChiSquare.h
  DifferentialDriveModel.cpp DifferentialDriveModel.h
  EkfSlam.cpp EkfSlam.h EkfSlamOptions.h
  EkfState.cpp EkfState.h
  FeatureIndex.cpp FeatureIndex.h
  FeatureKind.h
  LaserLineExtractor.cpp LaserLineExtractor.h
  LinearisedObservation.h
  LineFit.cpp LineFit.h
  LineModel.cpp LineModel.h
  LineSegment.cpp LineSegment.h
  MrclamDataset.cpp MrclamDataset.h
  MrclamRunner.cpp MrclamRunner.h
  OdometryIncrement.cpp OdometryIncrement.h
  PlaneBoundary.cpp PlaneBoundary.h
  PlaneExtractor.cpp PlaneExtractor.h
  PlaneModel.cpp PlaneModel.h
  PriorMap.cpp PriorMap.h
  RangeBearingModel.cpp RangeBearingModel.h
  RobotRangeBearingModel.cpp RobotRangeBearingModel.h
  SlamObservations.h
  SlamReport.cpp SlamReport.h
  SlamSnapshot.h
  TrajectoryMetrics.cpp TrajectoryMetrics.h
)
target_include_directories(cairn_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cairn_slam PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann cairn_common)
# CARMEN logs come gzipped; without zlib only plain-text logs load (a .gz gets an error message).
find_package(ZLIB)
if(ZLIB_FOUND)
  target_link_libraries(cairn_slam PRIVATE ZLIB::ZLIB)
  target_compile_definitions(cairn_slam PRIVATE CAIRN_HAVE_ZLIB=1)
endif()
target_compile_features(cairn_slam PUBLIC cxx_std_20)
# No -march=native here: Eigen's fixed-size types change alignment with the instruction set,
# so the library and every user must be built with the same flags (a mismatch crashed).

# Line-map XML as a prior map (issue 7): the one reader of that format is cairn_maps, which
# cairn_slam itself does not link (no OpenCV or Qt in the filter).
add_library(cairn_slam_prior STATIC PriorMapFile.cpp PriorMapFile.h)
target_link_libraries(cairn_slam_prior PUBLIC cairn_slam cairn_maps)
