#!/bin/sh
# Starts the central database of a deployment (issue 17): a PostgreSQL 15 cluster in DIR
# (initialised on the first run), on 127.0.0.1:PORT, with the database "cairn", and
# prints its URI for `cairn run --db` / the console's --db and how to stop it.
#   installer/start-postgres.sh DIR [PORT] [--listen ADDRESS[,ADDRESS…]]
# PORT: the one given, else the one DIR's cluster used before, else 5432 when free, else
# a spare one. Running again while it runs only prints the URI. Works as root (the server
# then runs as the postgres user) and as any other user.
# --listen: also listen on these addresses (e.g. the server's LAN address, or '*') for the
# coordinators on other machines. They log in as the role "cairn", which owns the
# database, with a password (SCRAM-SHA-256, made on the first run and kept in
# DIR/pgpass, mode 0600). The URI printed carries no password: libpq reads it from the
# file PGPASSFILE names (or ~/.pgpass), so it shows in no process list and no shell
# history. The role needs it from every address, loopback too; the postgres superuser
# stays trusted on loopback, for whoever has a shell on the server itself.
set -eu
usage() {
  echo "usage: $0 DIR [PORT] [--listen ADDRESS[,ADDRESS...]]" >&2
  exit 2
}
listen=
dirarg=
portarg=
while [ $# -gt 0 ]; do
  case "$1" in
  --listen)
    [ $# -ge 2 ] || usage
    listen=$2
    shift 2
    ;;
  -*) usage ;;
  *)
    if [ -z "$dirarg" ]; then dirarg=$1; elif [ -z "$portarg" ]; then portarg=$1; else usage; fi
    shift
    ;;
  esac
done
[ -n "$dirarg" ] || usage
if [ -n "$portarg" ]; then set -- "$dirarg" "$portarg"; else set -- "$dirarg"; fi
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
      echo "start-postgres: initdb failed, see $dir/initdb.log:" >&2
      tail -n 3 "$dir/initdb.log" >&2
      exit 1
    fi
  fi
  if ! pg_port_free "$port"; then
    echo "start-postgres: port $port is in use; give another: $0 $1 PORT" >&2
    exit 1
  fi
  # The addresses it listened on before, unless new ones are given.
  if [ -z "$listen" ] && [ -f "$dir/listen" ]; then listen=$(cat "$dir/listen"); fi
  if [ -n "$listen" ]; then
    pg_allow_password_logins "$data" cairn cairn
    echo "$listen" >"$dir/listen"
  fi
  # Quoted for the shell pg_ctl starts the server through ('*' would glob).
  if ! pg_start "$data" "$port" ${listen:+"-c listen_addresses='127.0.0.1,$listen'"}; then
    echo "start-postgres: the server did not start, see $data/log.txt" >&2
    exit 1
  fi
elif [ -n "$listen" ] && [ "$listen" != "$(cat "$dir/listen" 2>/dev/null)" ]; then
  echo "start-postgres: it runs already, not listening on $listen; stop it (below) and start it again with --listen" >&2
  exit 1
elif [ -f "$dir/port" ]; then
  port=$(cat "$dir/port")
fi
echo "$port" >"$dir/port"
pg_createdb "$port" cairn
if [ -f "$dir/listen" ]; then
  listen=$(cat "$dir/listen")
  if [ ! -f "$dir/pgpass" ]; then
    umask 077
    # 24 characters of [A-Za-z0-9]: no quoting needed in SQL, the pgpass file or a URI.
    password=$(tr -dc 'A-Za-z0-9' </dev/urandom | head -c 24)
    echo "*:$port:cairn:cairn:$password" >"$dir/pgpass"
  fi
  password=$(cut -d: -f5 "$dir/pgpass")
  pg_ensure_owner_role "$port" cairn cairn "$password"
  host=$(echo "$listen" | cut -d, -f1)
  if [ "$host" = "*" ] || [ "$host" = 0.0.0.0 ]; then host=$(hostname -f 2>/dev/null || hostname); fi
  echo "postgresql://cairn@$host:$port/cairn"
  echo "on each coordinator: copy $dir/pgpass there (mode 0600) and set PGPASSFILE to it, or append it to ~/.pgpass" >&2
else
  echo "postgresql://postgres@127.0.0.1:$port/cairn"
fi
echo "stop it with: $(if [ "$(id -u)" = 0 ]; then echo "runuser -u postgres -- "; fi)$PGBIN/pg_ctl -D '$data' -m fast stop" >&2
