# The installer's scripts: the deployment's central database (start-postgres.sh) with
# password logins from the network (issue 17), against a real PostgreSQL cluster.
cairn_add_test(test_start_postgres SOURCES test_start_postgres.cpp LIBS cairn_store Qt6::Network LABELS integration TIMEOUT 180)
