/* board.c - the ATmega328P as Grbl 1.1h sees it, on the host.

   Registers are plain memory (avr/io.h).  Of them only the stepper timer decides timing:
   Timer1 counts at 16 MHz / prescaler (TCCR1B's clock-select bits) in CTC mode and matches
   every OCR1A + 1 counts; while TIMSK1 enables the match interrupt, each match runs Grbl's
   stepper ISR.  The first match after the interrupt is switched on comes one whole period
   later.  The input pins read high, as Grbl's pull-ups leave an unconnected switch: no limit,
   no probe contact, no door, no reset.

   This file also stands in for Grbl's two hardware drivers that do not run on a host:
     - serial.c: Grbl's receive ring (RX_BUFFER_SIZE bytes), filled by the bytes the host's
       line delivers, with the real-time characters picked off as Grbl's receive interrupt
       picks them off; what Grbl writes goes straight onto the line to the host;
     - eeprom.c: an EEPROM of 1 KiB in memory, blank (0xFF) at power-up, so Grbl starts from
       its compiled-in defaults.
   and for avr-libc's busy waits (_delay_ms, _delay_us): simulated time passes in them, and
   every interrupt due meanwhile runs.

   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#include "grbl.h"
#include "driver.h"

volatile struct avr_registers avr_reg;
bool board_in_isr;

void board_power_up(void) {
  avr_reg.pinb = avr_reg.pinc = avr_reg.pind = 0xFF; /* pulled up: every switch open */
  avr_reg.sreg = 0;
}

/* ---------------------------------------------------------------- the stepper timer */
static bool timer_on;        /* the compare-match interrupt is enabled */
static uint64_t timer_match; /* the tick of its next match */
static long timer_starts;

static uint64_t timer_period(void) {
  static const uint32_t prescale[8] = {0, 1, 8, 64, 256, 1024, 1, 1};
  uint32_t divide = prescale[TCCR1B & 0x07];
  return ((uint64_t)OCR1A + 1) * (divide ? divide : 1);
}

/* TIMSK1 is written by Grbl's own code: look at it whenever the clock asks. */
static void timer_follow_mask(void) {
  bool enabled = (TIMSK1 & (1 << OCIE1A)) != 0;
  if (enabled && !timer_on) {
    timer_match = clock_now + timer_period();
    if (host_started()) timer_starts++;
  }
  timer_on = enabled;
}

uint64_t board_timer_due(void) {
  timer_follow_mask();
  return timer_on ? timer_match : NEVER;
}

long board_stepper_starts(void) { return timer_starts; }

bool board_stepper_running(void) {
  timer_follow_mask();
  return timer_on;
}

void board_timer_fire(void) {
  uint64_t fired = timer_match;
  board_in_isr = true;
  avr_isr_TIMER1_COMPA_vect();
  board_in_isr = false;
  timer_match = fired + timer_period(); /* the ISR may have set the next segment's rate */
  if (timer_match <= clock_now) timer_match = clock_now + 1; /* it waited inside (idle lock) */
  timer_follow_mask();
  driver_after_tick();
}

/* ---------------------------------------------------------------- busy waits */
static void busy_wait(double seconds) {
  driver_activity++; /* time passed: a loop around a delay is no idle spin */
  clock_run_until(clock_now + (uint64_t)(seconds * CLOCK_HZ));
}
void _delay_ms(double ms) { busy_wait(ms / 1000.0); }
void _delay_us(double us) { busy_wait(us / 1000000.0); }

/* ---------------------------------------------------------------- serial.c's API */
static uint8_t rx_ring[RX_BUFFER_SIZE + 1];
static unsigned rx_head, rx_tail; /* Grbl reads at the tail; bytes arrive at the head */
static bool looked_empty;         /* the main loop has seen the empty buffer since the last event */

static unsigned rx_used(void) {
  return (rx_head + RX_BUFFER_SIZE + 1 - rx_tail) % (RX_BUFFER_SIZE + 1);
}

void serial_init(void) { rx_head = rx_tail = 0; }
void serial_reset_read_buffer(void) { rx_tail = rx_head; }
uint8_t serial_get_rx_buffer_available(void) { return (uint8_t)(RX_BUFFER_SIZE - rx_used()); }
uint8_t serial_get_rx_buffer_count(void) { return (uint8_t)rx_used(); }
uint8_t serial_get_tx_buffer_count(void) { return 0; }
void serial_write(uint8_t data) {
  driver_activity++;
  host_grbl_wrote(data);
}

/* Grbl's main loop polls here.  It handles an empty buffer once (auto cycle start, the
   real-time checks); polled again with nothing new, it is idle and the next event happens. */
uint8_t serial_read(void) {
  if (rx_used() == 0 && looked_empty) {
    looked_empty = false;
    board_main_loop_idle();
  }
  if (rx_used() == 0) {
    looked_empty = true;
    return SERIAL_NO_DATA;
  }
  driver_activity++;
  uint8_t byte = rx_ring[rx_tail];
  rx_tail = (rx_tail + 1) % (RX_BUFFER_SIZE + 1);
  if (byte == '\n' || byte == '\r') host_line_read();
  return byte;
}

/* The receive interrupt: real-time commands act at once, other bytes go into the ring
   (a byte above 0x7F that is no command is dropped, as Grbl drops it; a full ring drops). */
void board_receive_byte(uint8_t byte) {
  switch (byte) {
  case CMD_RESET: mc_reset(); return;
  case CMD_STATUS_REPORT: system_set_exec_state_flag(EXEC_STATUS_REPORT); return;
  case CMD_CYCLE_START: system_set_exec_state_flag(EXEC_CYCLE_START); return;
  case CMD_FEED_HOLD: system_set_exec_state_flag(EXEC_FEED_HOLD); return;
  default: break;
  }
  if (byte > 0x7F) return;
  unsigned next = (rx_head + 1) % (RX_BUFFER_SIZE + 1);
  if (next == rx_tail) {
    host_count_overflow();
    return;
  }
  rx_ring[rx_head] = byte;
  rx_head = next;
}

/* ---------------------------------------------------------------- eeprom.c's API */
#define EEPROM_BYTES 1024 /* the 328P's */
static unsigned char eeprom[EEPROM_BYTES];
static bool eeprom_erased;

static unsigned char *eeprom_cell(unsigned int address) {
  if (!eeprom_erased) {
    memset(eeprom, 0xFF, sizeof eeprom);
    eeprom_erased = true;
  }
  return &eeprom[address % EEPROM_BYTES];
}

unsigned char eeprom_get_char(unsigned int address) { return *eeprom_cell(address); }
void eeprom_put_char(unsigned int address, unsigned char value) { *eeprom_cell(address) = value; }

/* Grbl's checksum over a record, as Grbl's eeprom.c computes it: its rotate is written with
   a logical or, so before each byte is added the running sum becomes 1 if it was not 0. */
static unsigned char checksum_add(unsigned char sum, unsigned char byte) {
  return (unsigned char)((sum != 0) + byte);
}

void memcpy_to_eeprom_with_checksum(unsigned int destination, char *source, unsigned int size) {
  unsigned char sum = 0;
  for (unsigned int k = 0; k < size; k++) {
    sum = checksum_add(sum, (unsigned char)source[k]);
    eeprom_put_char(destination + k, (unsigned char)source[k]);
  }
  eeprom_put_char(destination + size, sum);
}

int memcpy_from_eeprom_with_checksum(char *destination, unsigned int source, unsigned int size) {
  unsigned char sum = 0;
  for (unsigned int k = 0; k < size; k++) {
    unsigned char byte = eeprom_get_char(source + k);
    sum = checksum_add(sum, byte);
    destination[k] = (char)byte;
  }
  return sum == eeprom_get_char(source + size);
}
