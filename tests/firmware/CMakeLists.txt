# Firmware tests: QtTest programs that drive the C firmware through an in-memory HAL
# (fake_robot.h), the host simulator, and the real cairn-robot process.
cairn_add_test(test_fw_framer SOURCES test_fw_framer.cpp fake_robot.h LIBS cairn_firmware LABELS unit)
cairn_add_test(test_fw_commands SOURCES test_fw_commands.cpp fake_robot.h LIBS cairn_firmware LABELS unit)
cairn_add_test(test_fw_eeprom SOURCES test_fw_eeprom.cpp fake_robot.h LIBS cairn_firmware_world LABELS unit)
cairn_add_test(test_fw_motion SOURCES test_fw_motion.cpp fake_robot.h LIBS cairn_firmware_world LABELS unit)
cairn_add_test(test_fw_vectors SOURCES test_fw_vectors.cpp fake_robot.h LIBS cairn_firmware LABELS unit)
cairn_add_test(test_fw_process SOURCES test_fw_process.cpp LIBS cairn_firmware Qt6::Network LABELS integration TIMEOUT 60)
add_dependencies(test_fw_process cairn-robot)
# cairn-robot --world (issue 5): the process in resources/maps' office world.
cairn_add_test(test_fw_world SOURCES test_fw_world.cpp LIBS cairn_firmware Qt6::Network LABELS integration TIMEOUT 60)
add_dependencies(test_fw_world cairn-robot)
# Sensor sets (cairn-robot --sensors) and the depth camera's clouds, in process in the office world.
cairn_add_test(test_fw_sensor_sets SOURCES test_fw_sensor_sets.cpp fake_robot.h LIBS cairn_firmware_world LABELS integration TIMEOUT 60)
# The aerial robot's tracking controller (issue 18).
cairn_add_test(test_fw_tracking SOURCES test_fw_tracking.cpp LIBS cairn_firmware LABELS unit)
# The vision heading sensor (issue 16): the firmware module on a core/sim robot, each frame
# reported with its acquisition time on the robot's clock and the true heading within the bound.
cairn_add_test(test_fw_vision_heading SOURCES test_fw_vision_heading.cpp fake_robot.h LIBS cairn_firmware_world LABELS integration TIMEOUT 60)
