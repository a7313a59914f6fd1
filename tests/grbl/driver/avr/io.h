/* avr/io.h for the host build of Grbl: the ATmega328P's I/O registers as plain memory.

   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl).
   Grbl only reads and writes these; the driver reads the few that decide timing
   (TIMSK1, TCCR1B, OCR1A: the stepper timer) and leaves the rest alone. */
#ifndef SUBTRAJ_AVR_IO_H
#define SUBTRAJ_AVR_IO_H

#include <stdint.h>

struct avr_registers {
  uint8_t ddrb, portb, pinb, ddrc, portc, pinc, ddrd, portd, pind;
  uint8_t tccr0a, tccr0b, tcnt0, ocr0a, timsk0, tifr0;
  uint8_t tccr1a, tccr1b, timsk1, tifr1;
  uint16_t ocr1a, tcnt1;
  uint8_t tccr2a, tccr2b, ocr2a, timsk2;
  uint8_t pcicr, pcmsk0, pcmsk1, pcmsk2, pcifr;
  uint8_t mcusr, wdtcsr, sreg;
};
extern volatile struct avr_registers avr_reg;

#define DDRB   avr_reg.ddrb
#define PORTB  avr_reg.portb
#define PINB   avr_reg.pinb
#define DDRC   avr_reg.ddrc
#define PORTC  avr_reg.portc
#define PINC   avr_reg.pinc
#define DDRD   avr_reg.ddrd
#define PORTD  avr_reg.portd
#define PIND   avr_reg.pind
#define TCCR0A avr_reg.tccr0a
#define TCCR0B avr_reg.tccr0b
#define TCNT0  avr_reg.tcnt0
#define OCR0A  avr_reg.ocr0a
#define TIMSK0 avr_reg.timsk0
#define TIFR0  avr_reg.tifr0
#define TCCR1A avr_reg.tccr1a
#define TCCR1B avr_reg.tccr1b
#define TIMSK1 avr_reg.timsk1
#define TIFR1  avr_reg.tifr1
#define OCR1A  avr_reg.ocr1a
#define TCNT1  avr_reg.tcnt1
#define TCCR2A avr_reg.tccr2a
#define TCCR2B avr_reg.tccr2b
#define OCR2A  avr_reg.ocr2a
#define TIMSK2 avr_reg.timsk2
#define PCICR  avr_reg.pcicr
#define PCMSK0 avr_reg.pcmsk0
#define PCMSK1 avr_reg.pcmsk1
#define PCMSK2 avr_reg.pcmsk2
#define PCIFR  avr_reg.pcifr
#define MCUSR  avr_reg.mcusr
#define WDTCSR avr_reg.wdtcsr
#define SREG   avr_reg.sreg

/* bit numbers, as in the 328P data sheet */
#define CS10 0
#define CS11 1
#define CS12 2
#define WGM10 0
#define WGM11 1
#define WGM12 3
#define WGM13 4
#define COM1A0 6
#define COM1A1 7
#define COM1B0 4
#define COM1B1 5
#define OCIE1A 1
#define OCIE1B 2
#define TOIE1 0
#define CS00 0
#define CS01 1
#define CS02 2
#define WGM00 0
#define WGM01 1
#define WGM02 3
#define COM0A0 6
#define COM0A1 7
#define COM0B0 4
#define COM0B1 5
#define TOIE0 0
#define OCIE0A 1
#define OCIE0B 2
#define CS20 0
#define CS21 1
#define CS22 2
#define WGM20 0
#define WGM21 1
#define WGM22 3
#define COM2A0 6
#define COM2A1 7
#define PCIE0 0
#define PCIE1 1
#define PCIE2 2
#define PORF 0
#define EXTRF 1
#define BORF 2
#define WDRF 3

#endif
