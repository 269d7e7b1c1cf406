# Shell functions (POSIX sh, sourced) that run a PostgreSQL 15 cluster in a folder of its
# own, on loopback: the deployment's central database (start-postgres.sh) and the tests'
# throwaway server (tests/core/store/postgres_fixture.sh) start it the same way.
# Debian's initdb and postgres refuse to run as root: as root every server command runs
# as the postgres user, which must own the data folder.
PGBIN=${PGBIN:-/usr/lib/postgresql/15/bin}

# Runs a server command as whoever may run it.
pg_as_owner() {
  if [ "$(id -u)" = 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi
}

# Why no cluster can run here (empty: it can).
pg_unavailable() {
  if [ ! -x "$PGBIN/initdb" ]; then echo "no PostgreSQL binaries at $PGBIN"; return; fi
  if [ "$(id -u)" = 0 ] && ! id postgres >/dev/null 2>&1; then echo "no postgres user on this machine to run the server as"; fi
}

# pg_init DATA LOG: an empty cluster in DATA (superuser postgres, trusted on loopback).
pg_init() {
  mkdir -p "$1"
  if [ "$(id -u)" = 0 ]; then chown postgres "$1" "$(dirname "$1")"; fi
  pg_as_owner "$PGBIN/initdb" -D "$1" -A trust -U postgres -E UTF8 --locale=C.UTF-8 >"$2" 2>&1
}

# pg_start DATA PORT [server options…]: starts the cluster on 127.0.0.1:PORT, socket in DATA
# (quoted for the shell pg_ctl starts the server through: DATA may hold spaces, not quotes).
pg_start() {
  data=$1
  port=$2
  shift 2
  pg_as_owner "$PGBIN/pg_ctl" -D "$data" -l "$data/log.txt" -w -t 30 \
    -o "-p $port -k '$data' -c listen_addresses=127.0.0.1 $*" start >/dev/null 2>&1
}

# pg_running DATA: the cluster in DATA is up.
pg_running() {
  [ -f "$1/postmaster.pid" ] && pg_as_owner "$PGBIN/pg_ctl" -D "$1" status >/dev/null 2>&1
}

# pg_stop DATA: stops the cluster if it runs.
pg_stop() {
  if [ -f "$1/postmaster.pid" ]; then
    pg_as_owner "$PGBIN/pg_ctl" -D "$1" -w -t 30 -m fast stop >/dev/null 2>&1 || true
  fi
}

# pg_port_free PORT: nothing listens on it.
pg_port_free() {
  ! ss -ltnH 2>/dev/null | grep -q ":$1 "
}

# pg_spare_port: a random port in 20000–49999 that nothing listens on.
pg_spare_port() {
  while :; do
    p=$(( 20000 + $(od -An -N2 -tu2 /dev/urandom | tr -d ' ') % 30000 ))
    if pg_port_free "$p"; then echo "$p"; return; fi
  done
}

# pg_allow_password_logins DATA DATABASE ROLE: every TCP connection to DATABASE as ROLE,
# from any address, loopback too, needs ROLE's password (SCRAM-SHA-256). First match wins
# in pg_hba.conf, so these go above initdb's trusted loopback lines, which stay for the
# postgres superuser (whoever has a shell on the server). Idempotent.
pg_allow_password_logins() {
  hba=$1/pg_hba.conf
  if ! grep -q "^host $2 $3 0.0.0.0/0 scram-sha-256" "$hba"; then
    pg_as_owner sh -c "{ printf 'host %s %s 0.0.0.0/0 scram-sha-256\nhost %s %s ::/0 scram-sha-256\n' '$2' '$3' '$2' '$3'; cat '$hba'; } >'$hba.new' && mv '$hba.new' '$hba'"
  fi
}

# pg_ensure_owner_role PORT DATABASE ROLE PASSWORD: ROLE exists with PASSWORD and owns
# DATABASE (and so, on PostgreSQL 15, its public schema's CREATE right).
pg_ensure_owner_role() {
  "$PGBIN/psql" -q -h 127.0.0.1 -p "$1" -U postgres -d postgres -v ON_ERROR_STOP=1 >/dev/null <<SQL
SET password_encryption = 'scram-sha-256';
SELECT format('CREATE ROLE %I LOGIN', '$3') WHERE NOT EXISTS (SELECT 1 FROM pg_roles WHERE rolname = '$3') \gexec
ALTER ROLE "$3" WITH LOGIN PASSWORD '$4';
ALTER DATABASE "$2" OWNER TO "$3";
SQL
}

# pg_createdb PORT NAME: creates the database unless it exists.
pg_createdb() {
  if ! "$PGBIN/psql" -h 127.0.0.1 -p "$1" -U postgres -d postgres -tAc "SELECT 1 FROM pg_database WHERE datname = '$2'" |
    grep -q 1; then
    "$PGBIN/createdb" -h 127.0.0.1 -p "$1" -U postgres "$2"
  fi
}
