/* avr/pgmspace.h for the host build of Grbl: program memory is ordinary memory.
   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#ifndef SUBTRAJ_AVR_PGMSPACE_H
#define SUBTRAJ_AVR_PGMSPACE_H
#define PROGMEM
#define __flash   /* the named address space of avr-gcc: ordinary const data here */
#define PSTR(text) (text)
#define pgm_read_byte_near(address) (*(const unsigned char *)(address))
#define pgm_read_byte(address) (*(const unsigned char *)(address))
#endif
