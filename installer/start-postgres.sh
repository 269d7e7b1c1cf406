#!/bin/sh
# Starts the central database of a deployment (issue 17): a PostgreSQL 15 cluster in DIR
# (initialised on the first run), on 127.0.0.1:PORT, with the database "cairn", and
# prints its URI for `cairn run --db` / the console's --db and how to stop it.
#   installer/start-postgres.sh DIR [PORT]
# PORT: the one given, else the one DIR's cluster used before, else 5432 when free, else
# a spare one. Running again while it runs only prints the URI. Works as root (the server
# then runs as the postgres user) and as any other user.
set -eu
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 DIR [PORT]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
. "$here/postgres-cluster.sh"
mkdir -p "$1"
dir=$(cd "$1" && pwd)
data=$dir/data
why=$(pg_unavailable)
if [ -n "$why" ]; then
  echo "start-postgres: $why (install-deps.sh installs postgresql)" >&2
  exit 1
fi
if [ $# -eq 2 ]; then
  port=$2
elif [ -f "$dir/port" ]; then
  port=$(cat "$dir/port")
elif pg_port_free 5432; then
  port=5432
else
  port=$(pg_spare_port)
fi
if ! pg_running "$data"; then
  if [ ! -f "$data/PG_VERSION" ]; then
    if ! pg_init "$data" "$dir/initdb.log"; then
      echo "start-postgres: initdb failed, see $dir/initdb.log" >&2
      exit 1
    fi
  fi
  if ! pg_port_free "$port"; then
    echo "start-postgres: port $port is in use; give another: $0 $1 PORT" >&2
    exit 1
  fi
  if ! pg_start "$data" "$port"; then
    echo "start-postgres: the server did not start, see $data/log.txt" >&2
    exit 1
  fi
elif [ -f "$dir/port" ]; then
  port=$(cat "$dir/port")
fi
echo "$port" >"$dir/port"
pg_createdb "$port" cairn
echo "postgresql://postgres@127.0.0.1:$port/cairn"
echo "stop it with: $(if [ "$(id -u)" = 0 ]; then echo "runuser -u postgres -- "; fi)$PGBIN/pg_ctl -D $data -m fast stop" >&2
