# cairn_view3d: the live 3D view (issue 8). VTK through our own Qt6 bridge: Debian's VTK Qt
# module is built against Qt5, so GUISupportQt/RenderingQt are never requested (TOOLCHAIN.md).
find_package(Qt6 6.4 REQUIRED COMPONENTS OpenGL OpenGLWidgets)
set(CAIRN_VIEW3D_VTK_MODULES
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  FiltersCore FiltersGeneral FiltersSources
  RenderingCore RenderingOpenGL2
  IOGeometry IOPLY)
find_package(VTK 9.1 REQUIRED COMPONENTS ${CAIRN_VIEW3D_VTK_MODULES})
# For the tests, which call vtk_module_autoinit on their own targets.
set(CAIRN_VIEW3D_VTK_MODULES ${CAIRN_VIEW3D_VTK_MODULES} CACHE INTERNAL "VTK modules of cairn_view3d")

add_library(cairn_view3d STATIC
  scene_types.h
  floor_grid.cpp floor_grid.h
  chunked_geometry.cpp chunked_geometry.h
  covariance_geometry.cpp covariance_geometry.h
  camera_control.cpp camera_control.h
  robot_models.cpp robot_models.h
  team_scene_builder.cpp team_scene_builder.h
  vtk_view_widget.cpp vtk_view_widget.h
  vtk_view_host.cpp vtk_view_host.h
  scene_legend_widget.cpp scene_legend_widget.h)
target_include_directories(cairn_view3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(cairn_view3d
  PUBLIC cairn_slam cairn_maps cairn_protocol Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets ${VTK_LIBRARIES})
target_compile_definitions(cairn_view3d PRIVATE
  CAIRN_MODELS_SOURCE_DIR="${CMAKE_SOURCE_DIR}/resources/models"
  CAIRN_MODELS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cairn/models")
vtk_module_autoinit(TARGETS cairn_view3d MODULES ${VTK_LIBRARIES})

install(FILES
  ${CMAKE_SOURCE_DIR}/resources/models/wheeled_indoor.obj
  ${CMAKE_SOURCE_DIR}/resources/models/tracked_outdoor.ply
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn/models)
