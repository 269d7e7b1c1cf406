#!/bin/sh
# CTest fixture: a throwaway PostgreSQL 15 server on loopback for the store tests.
#   postgres_fixture.sh start DIR   initdb into DIR/data, start on a spare port, write DIR/port
#   postgres_fixture.sh stop DIR    stop it and remove DIR/data
#   postgres_fixture.sh halt DIR    stop it, keeping DIR/data and DIR/port (a server gone away)
#   postgres_fixture.sh resume DIR  start the halted server again on its port (and back)
# The cluster is run as the deployment's is (installer/postgres-cluster.sh), with fsync
# off: nothing of it outlives the tests. When the machine cannot run one (not root, no
# binaries), start writes the reason to DIR/skip_reason and succeeds, so the PostgreSQL
# tests skip with that reason.
set -u
cmd=$1
dir=$2
. "$(cd "$(dirname "$0")/../../../installer" && pwd)/postgres-cluster.sh"
data=$dir/data
options="-c fsync=off"

case "$cmd" in
start)
  mkdir -p "$dir"
  rm -f "$dir/port" "$dir/skip_reason"
  if [ "$(id -u)" != 0 ]; then echo "PostgreSQL tests need root to run a server as the postgres user" >"$dir/skip_reason"; exit 0; fi
  why=$(pg_unavailable)
  if [ -n "$why" ]; then echo "$why" >"$dir/skip_reason"; exit 0; fi
  pg_stop "$data"
  rm -rf "$data"
  if ! pg_init "$data" "$dir/initdb.log"; then
    echo "initdb failed, see $dir/initdb.log" >"$dir/skip_reason"; cat "$dir/initdb.log"; exit 1
  fi
  tries=0
  while [ $tries -lt 8 ]; do
    port=$(pg_spare_port)
    tries=$((tries + 1))
    if pg_start "$data" "$port" $options; then
      echo "$port" >"$dir/port"
      echo "PostgreSQL started on 127.0.0.1:$port ($data)"
      exit 0
    fi
  done
  echo "PostgreSQL did not start, see $data/log.txt" >"$dir/skip_reason"
  cat "$data/log.txt" 2>/dev/null
  exit 1
  ;;
halt)
  pg_stop "$data"
  echo "PostgreSQL halted"
  ;;
resume)
  port=$(cat "$dir/port")
  if ! pg_start "$data" "$port" $options; then
    echo "PostgreSQL did not start again on $port, see $data/log.txt"; exit 1
  fi
  echo "PostgreSQL resumed on 127.0.0.1:$port"
  ;;
stop)
  pg_stop "$data"
  rm -rf "$data" "$dir/port"
  echo "PostgreSQL stopped"
  ;;
*)
  echo "usage: $0 start|stop|halt|resume DIR" >&2
  exit 2
  ;;
esac
