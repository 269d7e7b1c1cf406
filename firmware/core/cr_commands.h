/* Command handling of the processing phase: one coordinator command in, replies and
 * an Ack (when auto_ack is on) out. */
#ifndef CR_COMMANDS_H
#define CR_COMMANDS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

struct cr_robot;

void cr_commands_handle(struct cr_robot *robot, uint8_t src, uint8_t type, const uint8_t *payload, uint8_t n);

#ifdef __cplusplus
}
#endif
#endif
