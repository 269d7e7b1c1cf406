/* A simulated robot: the real firmware (cr_robot) wired to a simulated body through a
 * HAL of its own. Everything lives in the struct, so a program can run many of them;
 * the console embeds robots this way, passing bytes through its in-memory transport. */
#ifndef SIM_ROBOT_H
#define SIM_ROBOT_H

#include <stddef.h>
#include <stdint.h>

#include "cr_robot.h"
#include "eeprom_file.h"
#include "sim_body.h"
#include "sim_world.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Receives the firmware's outgoing bytes; returns how many it took. */
typedef size_t (*cr_sim_write_fn)(void *context, const uint8_t *bytes, size_t n);

typedef struct cr_sim_robot {
    cr_robot firmware;
    sim_body body;
    sim_config config;
    const sim_world *world;
    sim_eeprom eeprom;
    cr_hal hal;
    cr_sim_write_fn write;
    void *write_context;
    uint32_t now_ms; /* simulated clock: advances one tick per step */
} cr_sim_robot;

/* Starts the firmware (boot-up report included). eeprom_path NULL = memory EEPROM.
 * Returns 0, or -1 when the EEPROM path is unusable. */
int cr_sim_robot_init(cr_sim_robot *robot, const sim_world *world, const sim_config *config, uint8_t id,
                      const char *eeprom_path, cr_sim_write_fn write, void *write_context);
void cr_sim_robot_receive(cr_sim_robot *robot, const uint8_t *bytes, size_t n);
/* Advances physics by one firmware tick, then runs the firmware tick. */
void cr_sim_robot_step(cr_sim_robot *robot);
uint8_t cr_sim_robot_tick_ms(const cr_sim_robot *robot);

#ifdef __cplusplus
}
#endif
#endif
