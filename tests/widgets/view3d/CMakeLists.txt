# Tests of the 3D view (widgets/view3d). GUI tests need OpenGL: they run under xvfb-run.
# The scene test runs on Qt's offscreen platform, where it also checks the no-GL answer.
if(NOT TARGET cairn_view3d)
  return()
endif()
find_package(VTK 9.1 REQUIRED COMPONENTS ${CAIRN_VIEW3D_VTK_MODULES})

add_library(cairn_view3d_testing STATIC synthetic_office.cpp synthetic_office.h view3d_test_helpers.h)
target_include_directories(cairn_view3d_testing PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(cairn_view3d_testing PUBLIC cairn_view3d)

cairn_add_test(test_view3d_scene SOURCES test_view3d_scene.cpp LIBS cairn_view3d_testing)
cairn_add_test(test_view3d_render SOURCES test_view3d_render.cpp LIBS cairn_view3d_testing LABELS gui GUI)
cairn_add_test(test_view3d_widget SOURCES test_view3d_widget.cpp LIBS cairn_view3d_testing LABELS gui GUI)
vtk_module_autoinit(TARGETS test_view3d_scene test_view3d_render test_view3d_widget MODULES ${VTK_LIBRARIES})

# The demo scene of docs/screenshot-3d.png: view3d_demo [out.png [width height]].
add_executable(view3d_demo view3d_demo.cpp)
target_link_libraries(view3d_demo PRIVATE cairn_view3d_testing)
vtk_module_autoinit(TARGETS view3d_demo MODULES ${VTK_LIBRARIES})
if(XVFB_RUN)
  cairn_next_display_server(server)
  add_test(NAME view3d_demo_renders
    COMMAND ${XVFB_RUN} -a -n ${server} -s "-screen 0 1600x1000x24" $<TARGET_FILE:view3d_demo> ${CMAKE_CURRENT_BINARY_DIR}/screenshot-3d.png)
  set_tests_properties(view3d_demo_renders PROPERTIES LABELS gui TIMEOUT 120 RUN_SERIAL TRUE
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;XDG_RUNTIME_DIR=${CAIRN_TEST_RUNTIME_DIR}")
endif()
