#!/bin/sh
# CTest fixture: a throwaway PostgreSQL 15 server on loopback for the store tests.
#   postgres_fixture.sh start DIR   initdb into DIR/data, start on a spare port, write DIR/port
#   postgres_fixture.sh stop DIR    stop it and remove DIR/data
#   postgres_fixture.sh halt DIR    stop it, keeping DIR/data and DIR/port (a server gone away)
#   postgres_fixture.sh resume DIR  start the halted server again on its port (and back)
# When the machine cannot run one (not root, no binaries), start writes the reason to
# DIR/skip_reason and succeeds, so the PostgreSQL tests skip with that reason.
set -u
cmd=$1
dir=$2
PGBIN=${PGBIN:-/usr/lib/postgresql/15/bin}
data=$dir/data

stop_server() {
  if [ -f "$data/postmaster.pid" ]; then
    runuser -u postgres -- "$PGBIN/pg_ctl" -D "$data" -w -t 30 -m fast stop >/dev/null 2>&1 || true
  fi
}

case "$cmd" in
start)
  mkdir -p "$dir"
  rm -f "$dir/port" "$dir/skip_reason"
  if [ "$(id -u)" != 0 ]; then echo "PostgreSQL tests need root to run a server as the postgres user" >"$dir/skip_reason"; exit 0; fi
  if [ ! -x "$PGBIN/initdb" ]; then echo "no PostgreSQL binaries at $PGBIN" >"$dir/skip_reason"; exit 0; fi
  if ! id postgres >/dev/null 2>&1; then echo "no postgres user on this machine" >"$dir/skip_reason"; exit 0; fi
  stop_server
  rm -rf "$data"
  mkdir -p "$data"
  chown postgres "$dir" "$data"
  if ! runuser -u postgres -- "$PGBIN/initdb" -D "$data" -A trust -U postgres -E UTF8 --locale=C.UTF-8 >"$dir/initdb.log" 2>&1; then
    echo "initdb failed, see $dir/initdb.log" >"$dir/skip_reason"; cat "$dir/initdb.log"; exit 1
  fi
  tries=0
  while [ $tries -lt 8 ]; do
    port=$(( 20000 + $(od -An -N2 -tu2 /dev/urandom | tr -d ' ') % 30000 ))
    tries=$((tries + 1))
    if ss -ltnH 2>/dev/null | grep -q ":$port "; then continue; fi
    if runuser -u postgres -- "$PGBIN/pg_ctl" -D "$data" -l "$data/log.txt" -w -t 30 \
         -o "-p $port -k $data -c listen_addresses=127.0.0.1 -c fsync=off" start >/dev/null 2>&1; then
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
  stop_server
  echo "PostgreSQL halted"
  ;;
resume)
  port=$(cat "$dir/port")
  if ! runuser -u postgres -- "$PGBIN/pg_ctl" -D "$data" -l "$data/log.txt" -w -t 30 \
       -o "-p $port -k $data -c listen_addresses=127.0.0.1 -c fsync=off" start >/dev/null 2>&1; then
    echo "PostgreSQL did not start again on $port, see $data/log.txt"; exit 1
  fi
  echo "PostgreSQL resumed on 127.0.0.1:$port"
  ;;
stop)
  stop_server
  rm -rf "$data" "$dir/port"
  echo "PostgreSQL stopped"
  ;;
*)
  echo "usage: $0 start|stop|halt|resume DIR" >&2
  exit 2
  ;;
esac
