# Link tests that need more than a socket pair: the USARSim link against the built-in
# Gamebots server, decoded through the coordinator.
cairn_add_test(test_usarsim_link SOURCES test_usarsim_link.cpp LIBS cairn_links cairn_team cairn_gamebots LABELS integration TIMEOUT 90)
