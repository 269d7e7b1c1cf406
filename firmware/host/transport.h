/* The virtual robot's link to a console: pty, serial port, UDP or TCP. All are
 * non-blocking; a missing or vanished peer is never an error, the robot keeps running
 * and talks again when a peer appears. */
#ifndef TRANSPORT_H
#define TRANSPORT_H

#include <stddef.h>
#include <stdint.h>
#include <sys/socket.h>

#include "options.h"

typedef struct transport {
  transport_kind kind;
  int fd;        /* pty master, serial port, UDP socket, or connected TCP client */
  int listen_fd; /* TCP */
  int peer_present;
  struct sockaddr_storage udp_peer;
  socklen_t udp_peer_length;
  char slave_path[256];
  char link_path[OPTIONS_PATH_MAX];
  char serial_path[OPTIONS_PATH_MAX];
  long baud;
  unsigned reopen_countdown; /* serial: reads until the next reopen attempt */
} transport;

/* Returns 0, or -1 with a reason in error. */
int transport_open(transport *t, const robot_options *options, char *error, size_t error_size);
/* Reads what is available now; 0 when nothing. */
size_t transport_read(transport *t, uint8_t *buffer, size_t size);
/* Returns the bytes taken; bytes for an absent peer are taken and dropped, as a radio
 * would send them into the void. */
size_t transport_write(transport *t, const uint8_t *bytes, size_t n);
void transport_close(transport *t);

#endif
