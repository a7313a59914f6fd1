/* driver.h - the parts of subtraj's Grbl test driver and how they meet.

   Grbl 1.1h's own sources (main loop, G-code parser, planner, stepper ISR) run unchanged on
   the host.  Around them the driver puts:
     board.c   the ATmega328P as Grbl sees it: registers, the stepper timer, the EEPROM, the
               busy waits, and Grbl's serial API over the modelled line (serial.c, eeprom.c of
               Grbl are the two hardware drivers it replaces);
     host.c    the computer streaming the program: its lines, the character-counting (or
               send-and-wait) protocol, the two directions of the 8N1 serial line, the log of
               Grbl's replies;
     clock.c   simulated time: the next hardware event (a stepper tick, a byte reaching Grbl,
               a reply reaching the host) happens whenever Grbl's main program waits;
     grbl_driver.c   the options, the hooks at Grbl's waiting points, the logs and the report.

   Part of subtraj's Grbl test driver.  It is built with Grbl (GPL-3.0-or-later), and so is
   GPL-3.0-or-later too (tests/grbl/vendor/grbl-1.1h/COPYING). */
#ifndef SUBTRAJ_GRBL_DRIVER_H
#define SUBTRAJ_GRBL_DRIVER_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#define CLOCK_HZ 16000000ULL /* the 328P's crystal: one tick is 62.5 ns */
#define NEVER UINT64_MAX

/* clock.c ------------------------------------------------------------------------------ */
extern uint64_t clock_now; /* ticks since power-up */
/* Run the earliest event due at or before `limit`; false if there is none. */
bool clock_step(uint64_t limit);
/* Let simulated time pass up to `until`, running every event due before. */
void clock_run_until(uint64_t until);
/* Grbl's main program waits: run the next event, whenever it comes; false if none will. */
bool clock_wait(void);
double clock_seconds(uint64_t ticks);

/* board.c ------------------------------------------------------------------------------ */
void board_power_up(void);
extern bool board_in_isr; /* the stepper ISR runs: no further stepper tick until it returns */
uint64_t board_timer_due(void); /* the next stepper tick (NEVER: the interrupt is off) */
void board_timer_fire(void);
bool board_stepper_running(void);
long board_stepper_starts(void); /* how often the stepper interrupt was switched on */
void board_receive_byte(uint8_t byte); /* a byte from the host reaches the UART */

/* grbl_driver.c ------------------------------------------------------------------------ */
void driver_after_tick(void);    /* after every stepper tick: the step trace */
extern unsigned long driver_activity; /* counts events, bytes read and written, blocks */
void board_main_loop_idle(void); /* Grbl's main loop has nothing to read */

/* host.c ------------------------------------------------------------------------------- */
struct host_options {
  double baud;       /* 8N1, 10 bits a byte; 0: the line takes no time */
  int window;        /* character counting: the most bytes in flight; 0: send and wait */
  double latency_s;  /* how long the host takes to answer a reply */
};
void host_setup(const struct host_options *options);
void host_add_line(const char *raw, int source_line, bool setting);
int host_program_lines(void);
bool host_done(void);            /* every line sent and answered */
bool host_started(void);         /* the settings are answered: the program is streaming */
uint64_t host_start_tick(void);
uint64_t host_last_reply_tick(void);
void host_grbl_ready(void);      /* Grbl printed its banner: start streaming */
uint64_t host_rx_due(void);      /* the next byte reaching Grbl */
void host_rx_fire(void);
uint64_t host_reply_due(void);   /* the next reply reaching the host */
void host_reply_fire(void);
void host_grbl_wrote(uint8_t byte); /* Grbl's UART sends a byte to the host */
int host_executing_line(void);      /* the source line Grbl is executing (0: a setting) */
void host_line_read(void);          /* Grbl's main loop read a line end */
void host_log_replies(FILE *log);
struct host_counts {
  long lines, bytes, errors, setting_errors, alarms, rx_overflows;
  char first_errors[1024];
};
const struct host_counts *host_counts(void);
void host_count_overflow(void);

#endif
