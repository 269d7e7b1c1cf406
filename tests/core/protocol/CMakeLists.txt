cairn_add_test(test_packet_framer SOURCES test_packet_framer.cpp LIBS cairn_protocol)
# The layout loader; the seeds of fuzz_layout_loader through its properties.
cairn_add_test(test_protocol_layout SOURCES test_protocol_layout.cpp ${CMAKE_SOURCE_DIR}/tests/fuzz/layout_loader_fuzz.cpp LIBS cairn_protocol)
cairn_add_test(test_payload_codec SOURCES test_payload_codec.cpp LIBS cairn_protocol)
cairn_add_test(test_laser_scan_assembler SOURCES test_laser_scan_assembler.cpp LIBS cairn_protocol)
cairn_add_test(test_protocol_vectors SOURCES test_protocol_vectors.cpp LIBS cairn_protocol)
cairn_add_test(test_command_hazard SOURCES test_command_hazard.cpp LIBS cairn_protocol)
