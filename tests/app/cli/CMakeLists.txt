# The subcommands: called in-process (map commands) or as the built `cairn` binary.
cairn_add_test(test_map_commands SOURCES test_map_commands.cpp LIBS cairn_cli LABELS integration)
cairn_add_test(test_cli_decode SOURCES test_cli_decode.cpp LIBS cairn_protocol LABELS integration)
add_dependencies(test_cli_decode cairn)
# `cairn sim --gamebots`: argument and world errors, then a client spawning a robot over TCP.
cairn_add_test(test_cli_sim SOURCES test_cli_sim.cpp LIBS Qt6::Network LABELS integration TIMEOUT 90)
add_dependencies(test_cli_sim cairn)
# `cairn run --db` into a database whose report inserts fail (a stand-in for a full disk): exit 1, rows_lost in the report.
cairn_add_test(test_cli_run_loss SOURCES test_cli_run_loss.cpp LIBS cairn_store LABELS integration slow TIMEOUT 120)
add_dependencies(test_cli_run_loss cairn)
if(TARGET cairn-robot)
  add_dependencies(test_cli_run_loss cairn-robot)
endif()
# `cairn run --db` records SLAM's poses and map snapshots; `cairn export` gives them back (issue 15).
cairn_add_test(test_cli_run_estimates SOURCES test_cli_run_estimates.cpp LIBS cairn_runtime LABELS integration slow TIMEOUT 120)
add_dependencies(test_cli_run_estimates cairn)
if(TARGET cairn-robot)
  add_dependencies(test_cli_run_estimates cairn-robot)
endif()
# `cairn run --center udp:…`: the coordinator's occupancy grid reaches a ControlCenter in the test, in tiles (issue 17).
cairn_add_test(test_cli_center_grid SOURCES test_cli_center_grid.cpp LIBS cairn_center LABELS integration slow TIMEOUT 150)
add_dependencies(test_cli_center_grid cairn)
if(TARGET cairn-robot)
  add_dependencies(test_cli_center_grid cairn-robot)
endif()
