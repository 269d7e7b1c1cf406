# The center link: messages by the layout, authenticated datagrams, map transfer through a
# lossy channel, and the fault relay on real loopback sockets.
cairn_add_test(test_center_messages SOURCES test_center_messages.cpp LIBS cairn_center_link)
cairn_add_test(test_secure_datagram SOURCES test_secure_datagram.cpp LIBS cairn_center_link)
cairn_add_test(test_map_transfer SOURCES test_map_transfer.cpp LIBS cairn_center_link)
cairn_add_test(test_grid_transfer SOURCES test_grid_transfer.cpp LIBS cairn_center_link)
cairn_add_test(test_fault_relay SOURCES test_fault_relay.cpp LIBS cairn_center_link LABELS integration)
cairn_add_test(test_center_link SOURCES test_center_link.cpp LIBS cairn_center_link LABELS integration TIMEOUT 60)
# The control center against coordinators played by the test over loopback UDP, with real
# local maps (data/: the final SLAM maps of the three building scenarios).
cairn_add_test(test_control_center SOURCES test_control_center.cpp LIBS cairn_center cairn_test_support LABELS integration)
