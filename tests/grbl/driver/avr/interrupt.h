/* avr/interrupt.h for the host build of Grbl: an interrupt handler is a plain function
   that the driver calls when its event comes due (ISR(TIMER1_COMPA_vect) becomes
   avr_isr_TIMER1_COMPA_vect).  sei/cli only record the flag: on the host nothing
   interrupts Grbl's main program except at the points where it waits.

   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#ifndef SUBTRAJ_AVR_INTERRUPT_H
#define SUBTRAJ_AVR_INTERRUPT_H

#include "io.h"

#define ISR(vector) void avr_isr_##vector(void)
#define sei() (avr_reg.sreg |= 0x80)
#define cli() (avr_reg.sreg &= (uint8_t)~0x80)

void avr_isr_TIMER1_COMPA_vect(void);

#endif
