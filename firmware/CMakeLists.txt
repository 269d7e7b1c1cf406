# Cairn robot firmware.
#   cairn_firmware       portable C99 core and modules (no POSIX, no heap): the MCU part
#   cairn_firmware_host  host parts in C: sensor sets, file-backed EEPROM
#   cairn_firmware_world C++ glue: the firmware's HAL fed by a core/sim robot in a
#                        loaded world (the room resources/maps/room.xml, or --world); lets
#                        the console embed simulated robots in-process
#   cairn_sim_clock      the clock file shared by a faster-than-real-time run (C)
#   cairn-robot          the virtual robot executable

set(CAIRN_FIRMWARE_MODULES
  communication dead_reckoning motor_driver velocity_pid ultrasonic compass infrared
  bumpers imu battery waypoint_navigation obstacle_avoidance gps laser depth_camera
  range_bearing vision_heading)
set(cairn_firmware_module_sources)
foreach(module ${CAIRN_FIRMWARE_MODULES})
  list(APPEND cairn_firmware_module_sources core/modules/mod_${module}.c core/modules/mod_${module}.h)
endforeach()

# The payload layout tables of every module and packet, generated from the layout file the
# console decodes by (firmware/tools/layout_tables.py; the rules are in its docstring).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(cairn_layout_file ${CMAKE_SOURCE_DIR}/resources/protocol/cairn-robot.json)
set(cairn_layout_generator ${CMAKE_CURRENT_SOURCE_DIR}/tools/layout_tables.py)
set(cairn_layout_tables_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(cairn_layout_tables ${cairn_layout_tables_dir}/cr_layout_tables.h ${cairn_layout_tables_dir}/cr_layout_tables.c)
add_custom_command(
  OUTPUT ${cairn_layout_tables}
  COMMAND Python3::Interpreter ${cairn_layout_generator} ${cairn_layout_file} ${cairn_layout_tables_dir}
  DEPENDS ${cairn_layout_file} ${cairn_layout_generator}
  COMMENT "Generating the firmware layout tables from cairn-robot.json"
  VERBATIM)

add_library(cairn_firmware STATIC
  ${cairn_layout_tables}
  core/cr_commands.c core/cr_commands.h
  core/cr_config.h
  core/cr_eeprom.c core/cr_eeprom.h
  core/cr_frame.c core/cr_frame.h
  core/cr_hal.h
  core/cr_layout.c core/cr_layout.h
  core/cr_math.c core/cr_math.h
  core/cr_module.h
  core/cr_modules.c
  core/cr_packets.c core/cr_packets.h
  core/cr_protocol.h
  core/cr_record_queue.c core/cr_record_queue.h
  core/cr_robot.c core/cr_robot.h
  core/cr_tracking.c core/cr_tracking.h
  core/cr_wire.c core/cr_wire.h
  ${cairn_firmware_module_sources})
target_include_directories(cairn_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core ${cairn_layout_tables_dir})
# Plain C: keep Qt's project-wide AUTOMOC/AUTOUIC/AUTORCC away from these targets.
set(cairn_c_target_properties C_EXTENSIONS OFF AUTOMOC OFF AUTOUIC OFF AUTORCC OFF LINKER_LANGUAGE C)
set_target_properties(cairn_firmware PROPERTIES ${cairn_c_target_properties} POSITION_INDEPENDENT_CODE ON)
find_library(CAIRN_LIBM m)
if(CAIRN_LIBM)
  target_link_libraries(cairn_firmware PUBLIC ${CAIRN_LIBM})
endif()

add_library(cairn_firmware_host STATIC
  host/sensor_set.c host/sensor_set.h
  host/eeprom_file.c host/eeprom_file.h)
target_include_directories(cairn_firmware_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host)
target_link_libraries(cairn_firmware_host PUBLIC cairn_firmware)
# fsync, rename and mkdir of the EEPROM file are POSIX.
target_compile_definitions(cairn_firmware_host PRIVATE _POSIX_C_SOURCE=200809L)
set_target_properties(cairn_firmware_host PROPERTIES ${cairn_c_target_properties} POSITION_INDEPENDENT_CODE ON)

# The clock file a faster-than-real-time run shares between the console and its robots
# (host/sim_clock.h); C, so the robot and the console's runtime (core/runtime) use one layout.
add_library(cairn_sim_clock STATIC host/sim_clock.c host/sim_clock.h)
target_include_directories(cairn_sim_clock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host)
target_compile_definitions(cairn_sim_clock PRIVATE _DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
set_target_properties(cairn_sim_clock PROPERTIES ${cairn_c_target_properties} POSITION_INDEPENDENT_CODE ON)

add_library(cairn_firmware_world STATIC host/world_robot.cpp host/world_robot.h)
target_link_libraries(cairn_firmware_world PUBLIC cairn_firmware_host cairn_sim)
set_target_properties(cairn_firmware_world PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF POSITION_INDEPENDENT_CODE ON)

add_executable(cairn-robot host/main.c host/transport.c host/transport.h host/options.c host/options.h
  host/link_delay.c host/link_delay.h)
target_link_libraries(cairn-robot PRIVATE cairn_firmware_world cairn_sim_clock util)
target_compile_definitions(cairn-robot PRIVATE _DEFAULT_SOURCE _POSIX_C_SOURCE=200809L
  # Where the room (room.xml) is found: the source tree, then the installed share/cairn.
  CAIRN_ROBOT_MAPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}/resources/maps"
  CAIRN_ROBOT_MAPS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cairn/maps")
# main.c stays C; the world glue brings C++ (and cairn_maps' Qt and OpenCV) in.
set_target_properties(cairn-robot PROPERTIES ${cairn_c_target_properties} LINKER_LANGUAGE CXX)
install(TARGETS cairn-robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
