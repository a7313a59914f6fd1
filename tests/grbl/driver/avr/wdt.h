/* avr/wdt.h for the host build of Grbl: no watchdog.
   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#ifndef SUBTRAJ_AVR_WDT_H
#define SUBTRAJ_AVR_WDT_H
#define wdt_reset()
#define wdt_disable()
#endif
