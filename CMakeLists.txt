cmake_minimum_required(VERSION 3.25)
project(Cairn VERSION 0.1.0
        DESCRIPTION "Operator console for teams of mapping robots"
        HOMEPAGE_URL "https://example.invalid/cairn"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CAIRN_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(CAIRN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAIRN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(CAIRN_BUILD_TESTS "Build the tests" ON)
option(CAIRN_BUILD_BENCHMARKS "Build the benchmark executables" ON)
# OFF: every subcommand, the runtime and the firmware, with no Qt Widgets, OpenGL, VTK or SDL
# (a server without display libraries); the window, widgets and their tests are left out.
option(CAIRN_GUI "Build the console window and the widgets" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(CAIRN_WERROR)
  add_compile_options(-Werror)
endif()
if(CAIRN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CAIRN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CAIRN_FUZZ needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere, so the fuzzer sees inside the libraries too.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Qt is needed by the console (core, widgets, app) and the tests; the firmware is plain C.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Network SerialPort Sql Concurrent Test)
if(CAIRN_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets)
endif()
qt_standard_project_setup()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(firmware)
add_subdirectory(core)
if(CAIRN_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
if(CAIRN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(installer)
