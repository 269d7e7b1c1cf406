#include "transport.h"

#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pty.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

static int set_nonblocking(int fd) {
  int flags = fcntl(fd, F_GETFL, 0);
  return flags < 0 ? -1 : fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

static void note(const char *what) { fprintf(stderr, "cairn-robot: %s\n", what); }

/* ---- pty ---- */

static int make_link(transport *t, const char *link, char *error, size_t size) {
  char temporary[OPTIONS_PATH_MAX + 32];
  snprintf(temporary, sizeof temporary, "%s.tmp.%ld", link, (long)getpid());
  unlink(temporary);
  /* rename() swaps the link in one step, so a console never sees it missing. */
  if (symlink(t->slave_path, temporary) != 0 || rename(temporary, link) != 0) {
    snprintf(error, size, "cannot create the link %s: %s", link, strerror(errno));
    unlink(temporary);
    return -1;
  }
  snprintf(t->link_path, sizeof t->link_path, "%s", link);
  return 0;
}

static int open_pty(transport *t, const robot_options *o, char *error, size_t size) {
  int master, slave;
  struct termios raw;
  if (openpty(&master, &slave, NULL, NULL, NULL) != 0) {
    snprintf(error, size, "openpty failed: %s", strerror(errno));
    return -1;
  }
  if (tcgetattr(master, &raw) == 0) {
    cfmakeraw(&raw);
    tcsetattr(master, TCSANOW, &raw);
  }
  snprintf(t->slave_path, sizeof t->slave_path, "%s", ttyname(slave) ? ttyname(slave) : "");
  /* Linux keeps what the master writes while no slave is open, so the boot-up report
   * waits for the console; the slave need not be held. */
  close(slave);
  set_nonblocking(master);
  t->fd = master;
  if (o->pty_link && make_link(t, o->pty_link, error, size) != 0) {
    close(master);
    t->fd = -1;
    return -1;
  }
  return 0;
}

/* ---- serial ---- */

static speed_t baud_constant(long baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return 0;
  }
}

static int open_serial_device(transport *t, char *error, size_t size) {
  struct termios tio;
  int fd = open(t->serial_path, O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    snprintf(error, size, "cannot open %s: %s", t->serial_path, strerror(errno));
    return -1;
  }
  if (tcgetattr(fd, &tio) == 0) {
    cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    cfsetispeed(&tio, baud_constant(t->baud));
    cfsetospeed(&tio, baud_constant(t->baud));
    tcsetattr(fd, TCSANOW, &tio);
  }
  t->fd = fd;
  return 0;
}

/* ---- UDP ---- */

static int open_udp(transport *t, const robot_options *o, char *error, size_t size) {
  struct addrinfo hints, *found = NULL;
  char port[16];
  int fd, rc;
  memset(&hints, 0, sizeof hints);
  hints.ai_socktype = SOCK_DGRAM;
  snprintf(port, sizeof port, "%d", o->udp_port);
  rc = getaddrinfo(o->udp_host, port, &hints, &found);
  if (rc != 0 || !found) {
    snprintf(error, size, "cannot resolve %s: %s", o->udp_host, gai_strerror(rc));
    return -1;
  }
  memcpy(&t->udp_peer, found->ai_addr, found->ai_addrlen);
  t->udp_peer_length = found->ai_addrlen;
  fd = socket(found->ai_family, SOCK_DGRAM, 0);
  if (fd >= 0) {
    struct sockaddr_storage local;
    socklen_t local_length;
    memset(&local, 0, sizeof local);
    if (found->ai_family == AF_INET6) {
      struct sockaddr_in6 *a = (struct sockaddr_in6 *)&local;
      a->sin6_family = AF_INET6;
      a->sin6_addr = in6addr_any;
      a->sin6_port = htons((uint16_t)o->listen_port);
      local_length = sizeof *a;
    } else {
      struct sockaddr_in *a = (struct sockaddr_in *)&local;
      a->sin_family = AF_INET;
      a->sin_addr.s_addr = htonl(INADDR_ANY);
      a->sin_port = htons((uint16_t)o->listen_port);
      local_length = sizeof *a;
    }
    if (bind(fd, (struct sockaddr *)&local, local_length) != 0) {
      snprintf(error, size, "cannot bind UDP port %d: %s", o->listen_port, strerror(errno));
      close(fd);
      fd = -1;
    }
  } else {
    snprintf(error, size, "cannot create a UDP socket: %s", strerror(errno));
  }
  freeaddrinfo(found);
  if (fd < 0) return -1;
  set_nonblocking(fd);
  t->fd = fd;
  t->peer_present = 1;
  return 0;
}

/* ---- TCP ---- */

static int open_tcp(transport *t, const robot_options *o, char *error, size_t size) {
  struct sockaddr_in address;
  int yes = 1;
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) {
    snprintf(error, size, "cannot create a TCP socket: %s", strerror(errno));
    return -1;
  }
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  memset(&address, 0, sizeof address);
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_ANY);
  address.sin_port = htons((uint16_t)o->tcp_port);
  if (bind(fd, (struct sockaddr *)&address, sizeof address) != 0 || listen(fd, 1) != 0) {
    snprintf(error, size, "cannot listen on TCP port %d: %s", o->tcp_port, strerror(errno));
    close(fd);
    return -1;
  }
  set_nonblocking(fd);
  t->listen_fd = fd;
  return 0;
}

static void tcp_drop_client(transport *t) {
  if (t->fd >= 0) close(t->fd);
  t->fd = -1;
  t->peer_present = 0;
  note("console disconnected; waiting for the next one");
}

static void tcp_accept(transport *t) {
  int yes = 1;
  int fd = accept(t->listen_fd, NULL, NULL);
  if (fd < 0) return;
  set_nonblocking(fd);
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  t->fd = fd;
  t->peer_present = 1;
  note("console connected");
}

/* ---- common ---- */

int transport_open(transport *t, const robot_options *o, char *error, size_t size) {
  memset(t, 0, sizeof *t);
  t->fd = -1;
  t->listen_fd = -1;
  t->kind = o->transport;
  switch (o->transport) {
    case TRANSPORT_PTY: return open_pty(t, o, error, size);
    case TRANSPORT_SERIAL:
      if (baud_constant(o->baud) == 0) {
        snprintf(error, size, "unsupported baud rate %ld (9600 ... 921600)", o->baud);
        return -1;
      }
      snprintf(t->serial_path, sizeof t->serial_path, "%s", o->serial_device);
      t->baud = o->baud;
      if (open_serial_device(t, error, size) != 0) return -1;
      t->peer_present = 1;
      return 0;
    case TRANSPORT_UDP: return open_udp(t, o, error, size);
    case TRANSPORT_TCP: return open_tcp(t, o, error, size);
    default: snprintf(error, size, "no transport"); return -1;
  }
}

size_t transport_read(transport *t, uint8_t *buffer, size_t size) {
  ssize_t n;
  if (t->kind == TRANSPORT_TCP && t->fd < 0) tcp_accept(t);
  if (t->kind == TRANSPORT_SERIAL && t->fd < 0) {
    /* A vanished USB adapter: try to open it again about once a second. */
    char ignored[256];
    if (t->reopen_countdown > 0) {
      t->reopen_countdown--;
      return 0;
    }
    t->reopen_countdown = 50;
    if (open_serial_device(t, ignored, sizeof ignored) == 0) note("serial port open again");
    return 0;
  }
  if (t->fd < 0) return 0;
  if (t->kind == TRANSPORT_UDP)
    n = recvfrom(t->fd, buffer, size, 0, NULL, NULL);
  else
    n = read(t->fd, buffer, size);
  if (n > 0) {
    t->peer_present = 1;
    return (size_t)n;
  }
  if (n == 0) {
    if (t->kind == TRANSPORT_TCP) tcp_drop_client(t);
    return 0;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
    if (t->kind == TRANSPORT_PTY) t->peer_present = 1; /* EAGAIN on a master means a slave is open */
    return 0;
  }
  if (t->kind == TRANSPORT_PTY) {
    /* EIO: no slave open. Keep the master so the same /dev/pts/N stays valid. */
    t->peer_present = 0;
  } else if (t->kind == TRANSPORT_TCP) {
    tcp_drop_client(t);
  } else if (t->kind == TRANSPORT_SERIAL) {
    note("serial port lost; retrying");
    close(t->fd);
    t->fd = -1;
    t->peer_present = 0;
  }
  /* UDP: ICMP errors from an absent console are of no interest. */
  return 0;
}

size_t transport_write(transport *t, const uint8_t *bytes, size_t n) {
  ssize_t written;
  if (t->fd < 0) return n;
  if (t->kind == TRANSPORT_UDP)
    written = sendto(t->fd, bytes, n, 0, (struct sockaddr *)&t->udp_peer, t->udp_peer_length);
  else if (t->kind == TRANSPORT_TCP)
    written = send(t->fd, bytes, n, MSG_NOSIGNAL);
  else
    written = write(t->fd, bytes, n);
  if (written >= 0) return (size_t)written;
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ENOBUFS)
    /* A full buffer with nobody reading it is not worth waiting for. */
    return t->peer_present ? 0 : n;
  if (t->kind == TRANSPORT_TCP && (errno == EPIPE || errno == ECONNRESET)) tcp_drop_client(t);
  return n;
}

void transport_close(transport *t) {
  if (t->link_path[0]) {
    char target[sizeof t->slave_path];
    ssize_t n = readlink(t->link_path, target, sizeof target - 1);
    /* Remove the link only while it is still ours: a newer robot may own it. */
    if (n > 0) {
      target[n] = '\0';
      if (strcmp(target, t->slave_path) == 0) unlink(t->link_path);
    }
  }
  if (t->fd >= 0) close(t->fd);
  if (t->listen_fd >= 0) close(t->listen_fd);
  t->fd = -1;
  t->listen_fd = -1;
}
