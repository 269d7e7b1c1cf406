/* Communication module: network ID, report and ACK destinations, auto-ACK, tick. */
#ifndef MOD_COMMUNICATION_H
#define MOD_COMMUNICATION_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_communication_settings {
  uint8_t robot_id;
  uint8_t report_destination;
  uint8_t ack_destination;
  uint8_t auto_ack;
  uint8_t tick_ms;
} cr_communication_settings;

typedef struct cr_communication_data {
  uint16_t rx_packets;
  uint16_t rx_rejected;
  uint16_t tx_packets;
  uint16_t tx_dropped;
  uint32_t uptime_ms;
} cr_communication_data;

typedef struct cr_communication {
  cr_communication_settings settings;
  cr_communication_data data;
} cr_communication;

extern const cr_module_info cr_module_communication;

#ifdef __cplusplus
}
#endif
#endif
