# Links over real devices and sockets: a serial link on a pseudo-terminal, and the USARSim
# link against the built-in Gamebots server, decoded through the coordinator.
cairn_add_test(test_link SOURCES test_link.cpp LIBS cairn_links cairn_test_support LABELS integration)
cairn_add_test(test_usarsim_link SOURCES test_usarsim_link.cpp LIBS cairn_links cairn_team cairn_gamebots LABELS integration TIMEOUT 90)
