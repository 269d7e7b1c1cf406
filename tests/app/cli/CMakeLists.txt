# The subcommands: called in-process (map commands) or as the built `cairn` binary.
cairn_add_test(test_map_commands SOURCES test_map_commands.cpp LIBS cairn_cli LABELS integration)
cairn_add_test(test_cli_decode SOURCES test_cli_decode.cpp LIBS cairn_protocol LABELS integration)
add_dependencies(test_cli_decode cairn)
# `cairn sim --gamebots`: argument and world errors, then a client spawning a robot over TCP.
cairn_add_test(test_cli_sim SOURCES test_cli_sim.cpp LIBS Qt6::Network LABELS integration TIMEOUT 90)
add_dependencies(test_cli_sim cairn)
