/* util/delay.h for the host build of Grbl: a busy wait lets simulated time pass (the
   driver runs the interrupts that come due meanwhile).
   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#ifndef SUBTRAJ_UTIL_DELAY_H
#define SUBTRAJ_UTIL_DELAY_H
void _delay_ms(double ms);
void _delay_us(double us);
#endif
