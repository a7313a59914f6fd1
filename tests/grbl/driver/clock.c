/* clock.c - simulated time for subtraj's Grbl test driver.

   Nothing happens between events: Grbl's main program runs in no time until it waits (for a
   byte, for room in the planner, for the planner to empty, in a delay), and then the clock
   jumps to the earliest of the three kinds of event and runs it:
     - the stepper timer's compare match (Grbl's stepper ISR), unless that ISR is running;
     - a byte from the host reaching Grbl's UART;
     - a reply of Grbl's reaching the host.
   Ties go in that order, so a run is the same every time.

   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#include "driver.h"

uint64_t clock_now;

double clock_seconds(uint64_t ticks) { return (double)ticks / (double)CLOCK_HZ; }

bool clock_step(uint64_t limit) {
  uint64_t due[3] = {board_in_isr ? NEVER : board_timer_due(), host_rx_due(), host_reply_due()};
  int which = -1;
  for (int k = 0; k < 3; k++) {
    if (due[k] != NEVER && (which < 0 || due[k] < due[which])) which = k;
  }
  if (which < 0 || due[which] > limit) return false;
  if (due[which] > clock_now) clock_now = due[which];
  driver_activity++;
  switch (which) {
  case 0: board_timer_fire(); break;
  case 1: host_rx_fire(); break;
  default: host_reply_fire(); break;
  }
  return true;
}

void clock_run_until(uint64_t until) {
  while (clock_step(until)) {
  }
  if (until > clock_now) clock_now = until;
}

bool clock_wait(void) { return clock_step(NEVER); }
