# Test programs: one QtTest executable per unit, registered with CTest. The folders mirror
# the tree (core/<folder>, widgets/…, app/console, app/cli, firmware); support/ holds the
# fake robot and the team harness the integration tests share. Labels: unit, integration,
# gui, slow. Data the tests read lives beside them in data/.

set(CAIRN_TEST_RUNTIME_DIR ${CMAKE_BINARY_DIR}/test-runtime)
file(MAKE_DIRECTORY ${CAIRN_TEST_RUNTIME_DIR})
file(CHMOD ${CAIRN_TEST_RUNTIME_DIR} DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
if(DEFINED ENV{CAIRN_DATA})
  set(CAIRN_DATA_DIR "$ENV{CAIRN_DATA}")
else()
  get_filename_component(CAIRN_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
endif()
find_program(XVFB_RUN xvfb-run)

# cairn_next_display_server(VAR): a server number no other GUI test starts its xvfb-run -a
# search at. Two xvfb-run started at the same moment (ctest --parallel) with the same start
# would race for one display, and one test then loses its X server halfway (seen once:
# "bad X server connection").
function(cairn_next_display_server VAR)
  get_property(gui_tests GLOBAL PROPERTY CAIRN_GUI_TEST_COUNT)
  if(NOT gui_tests)
    set(gui_tests 0)
  endif()
  math(EXPR server "100 + 4 * ${gui_tests}")
  math(EXPR gui_tests "${gui_tests} + 1")
  set_property(GLOBAL PROPERTY CAIRN_GUI_TEST_COUNT ${gui_tests})
  set(${VAR} ${server} PARENT_SCOPE)
endfunction()

# cairn_add_test(NAME SOURCES a.cpp... [LIBS ...] [LABELS ...] [TIMEOUT s] [GUI])
#   GUI: the test needs OpenGL, so it runs under xvfb-run with the xcb platform;
#   every other test runs with Qt's offscreen platform.
function(cairn_add_test NAME)
  cmake_parse_arguments(T "GUI" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${NAME} ${T_SOURCES})
  target_link_libraries(${NAME} PRIVATE Qt6::Test ${T_LIBS})
  target_include_directories(${NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${NAME} PRIVATE
    CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CAIRN_TESTS_DIR="${CMAKE_SOURCE_DIR}/tests"
    CAIRN_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(T_GUI AND XVFB_RUN)
    cairn_next_display_server(server)
    # -noreset: by default Xvfb resets when its last client disconnects, and a connection
    # made during the reset fails (VTK: "bad X server connection"). A test that closes its
    # render window before opening the next hit that whenever the machine was busy.
    add_test(NAME ${NAME} COMMAND ${XVFB_RUN} -a -n ${server} -s "-screen 0 1280x800x24 -noreset" $<TARGET_FILE:${NAME}>)
    # Alone: the OpenGL tests render in software and are timed by their own frames.
    set_tests_properties(${NAME} PROPERTIES RUN_SERIAL TRUE)
    set(platform xcb)
  else()
    add_test(NAME ${NAME} COMMAND ${NAME})
    set(platform offscreen)
  endif()
  # A test whose every function skipped (QSKIP: no data set, no cairn-robot) is reported as
  # skipped, not passed: QtTest's totals then count only initTestCase and cleanupTestCase
  # as passed, and no failure.
  set_tests_properties(${NAME} PROPERTIES
    SKIP_REGULAR_EXPRESSION "Totals: [0-2] passed, 0 failed, [1-9][0-9]* skipped"
    LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "QT_QPA_PLATFORM=${platform};XDG_RUNTIME_DIR=${CAIRN_TEST_RUNTIME_DIR};CAIRN_DATA=${CAIRN_DATA_DIR};SDL_VIDEODRIVER=dummy")
endfunction()

add_subdirectory(support)
foreach(area core/protocol core/links core/team core/slam core/fusion core/eval core/store core/sim core/maps core/runtime core/globalmap core/center firmware app/cli installer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(CAIRN_GUI)
  add_subdirectory(widgets)
  add_subdirectory(app/console)
endif()
if(CAIRN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
