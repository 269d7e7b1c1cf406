# Simulator tests: worlds and ray casting, robots and sensors, the firmware driving a
# simulated robot through the office world.
cairn_add_test(test_sim_world SOURCES test_sim_world.cpp LIBS cairn_sim)
cairn_add_test(test_sim_robot SOURCES test_sim_robot.cpp LIBS cairn_sim)
cairn_add_test(test_sim_firmware SOURCES test_sim_firmware.cpp ${CMAKE_SOURCE_DIR}/tests/firmware/fake_robot.h
  LIBS cairn_firmware_world LABELS integration TIMEOUT 120)
target_include_directories(test_sim_firmware PRIVATE ${CMAKE_SOURCE_DIR}/tests/firmware)
# The Gamebots (USARSim) protocol and the built-in server over a real TCP socket; the
# parser's fuzz entry replays its seed corpus.
cairn_add_test(test_gamebots SOURCES test_gamebots.cpp ${CMAKE_SOURCE_DIR}/tests/fuzz/gamebots_message_fuzz.cpp LIBS cairn_gamebots Qt6::Network LABELS integration TIMEOUT 60)
# The sensor errors pose fusion needs (issue 16): gyro scale, accelerometer bias and scale,
# slip events, the late vision heading; all off by default.
cairn_add_test(test_sim_inertial SOURCES test_sim_inertial.cpp LIBS cairn_sim)
# The quad-rotor (issue 18): flight, the drag the IMU feels, the downward camera's tracker.
cairn_add_test(test_aerial_robot SOURCES test_aerial_robot.cpp LIBS cairn_sim)
