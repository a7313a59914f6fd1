/* grbl_driver.c - run a G-code program through Grbl 1.1h's own, unmodified code on the host,
   deterministically, event by event, and report what Grbl answered, how long the program
   took and what the machine did.

   usage: grbl_driver [options] PROGRAM        (PROGRAM '-' reads stdin)
     -s LINE     a line sent before the program, e.g. '$110=6000' (repeatable)
     -b BAUD     serial speed, 8N1 (default 115200; 0: the line takes no time)
     -w BYTES    character-counting window (default 127); 0: send and wait for each reply
     -c MS       AVR time per planned block: parsing and planning (default 0)
     -l MS       the host's reaction time to each reply (default 0)
     -r FILE     Grbl's replies, one a line: SOURCE_LINE<TAB>ok|error:N ('$' for a setting,
                 '-' for a message that answers no line)
     -k FILE     the planned blocks: float64 records (t_s, source_line, x, y, z, feed, rapid)
     -t FILE     the machine position after every step: float64 records (t_s, x, y, z)
     -m SECONDS  give up after this much simulated time (default 86400)
   stdout: one JSON object.  Times are from the first byte of the program leaving the host;
   positions are machine coordinates in mm.  Exit status: 0 the program ran to its end
   (with or without error replies), 2 bad usage, 3 the simulation could not finish.

   Where Grbl waits, simulated time passes (clock.c): in its main loop with nothing to read,
   in its loops that wait for room in the planner, for the planner to empty, for a probe, and
   in a delay.  These and the block log are reached with the linker's --wrap (of
   protocol_execute_realtime, protocol_buffer_synchronize, plan_buffer_line) and through the
   stand-ins for Grbl's serial and EEPROM drivers (board.c); nothing of Grbl is edited.  An M0 pause is resumed at once (the
   operator presses cycle start).  The cycle time ends at the later of the last step and the
   last reply.

   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "grbl.h"
#include "driver.h"

int grbl_main(void); /* Grbl's main(), renamed when main.c is compiled */

static uint64_t cpu_ticks_per_block, limit_ticks;
static FILE *block_log, *trace_log;
static const char *program_name = "-";
static struct host_options line_options;

static long blocks, pauses;
unsigned long driver_activity;
static bool stepped;
static uint64_t first_step_tick, last_step_tick;
static int32_t last_position[N_AXIS];

static void fail(const char *what) {
  fprintf(stderr, "grbl_driver: %s: %s (at %.4f s)\n", program_name, what,
          clock_seconds(clock_now));
  exit(3);
}

static double since_start(uint64_t tick) {
  return host_started() ? clock_seconds(tick - host_start_tick()) : 0.0;
}

/* ---------------------------------------------------------------- the report */
static void json_string(const char *text) {
  putchar('"');
  for (const char *c = text; *c; c++) {
    if (*c == '"' || *c == '\\') putchar('\\');
    if ((unsigned char)*c >= ' ') putchar(*c);
  }
  putchar('"');
}

static void report_and_exit(void) {
  const struct host_counts *counts = host_counts();
  uint64_t end = host_last_reply_tick();
  if (stepped && last_step_tick > end) end = last_step_tick;
  if (end < host_start_tick()) end = host_start_tick();
  if (block_log) fclose(block_log);
  if (trace_log) fclose(trace_log);
  printf("{\"program\": ");
  json_string(program_name);
  printf(", \"cycle_time_s\": %.6f, \"motion_time_s\": %.6f, \"lines_sent\": %ld, "
         "\"bytes_sent\": %ld, \"blocks\": %ld, \"errors\": %ld, \"setting_errors\": %ld, "
         "\"alarms\": %ld, \"rx_overflows\": %ld, \"stepper_starts\": %ld, \"pauses\": %ld, "
         "\"first_errors\": ",
         since_start(end), stepped ? clock_seconds(last_step_tick - first_step_tick) : 0.0,
         counts->lines, counts->bytes, blocks, counts->errors, counts->setting_errors,
         counts->alarms, counts->rx_overflows, board_stepper_starts(), pauses);
  json_string(counts->first_errors);
  printf(", \"final_mpos\": [%.4f, %.4f, %.4f], \"baud\": %.0f, \"window\": %d, "
         "\"cpu_ms_per_block\": %.3f}\n",
         sys_position[X_AXIS] / settings.steps_per_mm[X_AXIS],
         sys_position[Y_AXIS] / settings.steps_per_mm[Y_AXIS],
         sys_position[Z_AXIS] / settings.steps_per_mm[Z_AXIS], line_options.baud, line_options.window,
         clock_seconds(cpu_ticks_per_block) * 1000.0);
  fflush(stdout);
  exit(0);
}

/* ---------------------------------------------------------------- waiting points */
static bool machine_at_rest(void) {
  return plan_get_current_block() == NULL && !board_stepper_running();
}

/* Grbl waits for something to happen; `what` names the wait if nothing ever will. */
static void wait_for(const char *what) {
  if (host_started() && clock_now - host_start_tick() > limit_ticks) fail("time limit reached");
  if (clock_wait()) return;
  if (host_done() && machine_at_rest()) report_and_exit();
  char message[160];
  snprintf(message, sizeof message, "stuck %s (state %d, planner %s, %s)", what, sys.state,
           plan_get_current_block() ? "busy" : "empty",
           host_done() ? "every line answered" : "lines unanswered");
  fail(message);
}

/* the main loop polled its empty receive buffer twice (board.c) */
void board_main_loop_idle(void) { wait_for("in the main loop"); }

/* Grbl's own loop (protocol.c), which spins on calls inside protocol.c that no wrap can see;
   here it calls the wrapped check below, which lets time pass. */
static void *last_place; /* where protocol_execute_realtime was called from last */
static unsigned long last_activity;

void __wrap_protocol_buffer_synchronize(void) {
  last_place = NULL; /* a wait begins: its first turn never waits */
  protocol_auto_cycle_start();
  for (;;) {
    protocol_execute_realtime();
    if (sys.abort) return;
    if (plan_get_current_block() == NULL && sys.state != STATE_CYCLE) return;
  }
}

/* Every loop in which Grbl waits outside protocol.c (mc_line waiting for room in the planner,
   the probe cycle, ...) calls protocol_execute_realtime on each turn.  A call from the same
   place as the last, with nothing done since (no event, no byte read or written, no block
   planned) and nothing changed by Grbl's real-time checks (the machine's state), is such a
   loop turning: the next event happens before the loop looks again.  An M0 pause (a feed
   hold with the planner empty) is resumed at once. */
void __real_protocol_execute_realtime(void);
void __wrap_protocol_execute_realtime(void) {
  void *place = __builtin_return_address(0);
  bool same_turn = place == last_place && driver_activity == last_activity;
  if ((sys_rt_exec_state & EXEC_FEED_HOLD) && plan_get_current_block() == NULL &&
      sys.state == STATE_IDLE) {
    system_clear_exec_state_flag(EXEC_FEED_HOLD);
    pauses++;
  }
  uint8_t state = sys.state, suspend = sys.suspend;
  __real_protocol_execute_realtime();
  if (same_turn && sys.state == state && sys.suspend == suspend && !sys.abort) {
    wait_for("in a loop of Grbl's");
  }
  last_place = place;
  last_activity = driver_activity;
  static uint64_t spin_tick;
  static long spins;
  spins = clock_now == spin_tick ? spins + 1 : 0;
  spin_tick = clock_now;
  if (spins > 10000000) fail("Grbl spins without letting time pass (a loop the driver misses)");
}

uint8_t __real_plan_buffer_line(float *target, plan_line_data_t *pl_data);
uint8_t __wrap_plan_buffer_line(float *target, plan_line_data_t *pl_data) {
  uint8_t result = __real_plan_buffer_line(target, pl_data);
  driver_activity++;
  if (result == PLAN_EMPTY_BLOCK || !host_started()) return result;
  blocks++;
  if (block_log) {
    double record[7] = {since_start(clock_now), (double)host_executing_line(),
                        target[X_AXIS], target[Y_AXIS], target[Z_AXIS], pl_data->feed_rate,
                        (pl_data->condition & PL_COND_FLAG_RAPID_MOTION) ? 1.0 : 0.0};
    fwrite(record, sizeof record, 1, block_log);
  }
  if (cpu_ticks_per_block) clock_run_until(clock_now + cpu_ticks_per_block);
  return result;
}

/* after every stepper tick (board.c) */
void driver_after_tick(void) {
  if (memcmp(last_position, (const void *)sys_position, sizeof last_position) == 0) return;
  memcpy(last_position, (const void *)sys_position, sizeof last_position);
  if (!host_started()) return;
  if (!stepped) first_step_tick = clock_now;
  stepped = true;
  last_step_tick = clock_now;
  if (trace_log) {
    double record[4] = {since_start(clock_now),
                        sys_position[X_AXIS] / settings.steps_per_mm[X_AXIS],
                        sys_position[Y_AXIS] / settings.steps_per_mm[Y_AXIS],
                        sys_position[Z_AXIS] / settings.steps_per_mm[Z_AXIS]};
    fwrite(record, sizeof record, 1, trace_log);
  }
}

/* ---------------------------------------------------------------- start */
static void usage(const char *problem) {
  fprintf(stderr, "grbl_driver: %s\nusage: grbl_driver [-s LINE]... [-b BAUD] [-w BYTES] "
          "[-c MS] [-l MS] [-r FILE] [-k FILE] [-t FILE] [-m SECONDS] PROGRAM\n", problem);
  exit(2);
}

static double number(const char *text, const char *option) {
  char *end;
  errno = 0;
  double value = strtod(text, &end);
  if (errno || end == text || *end || value < 0) {
    char message[80];
    snprintf(message, sizeof message, "%s wants a number of at least 0, got '%s'", option, text);
    usage(message);
  }
  return value;
}

static FILE *open_log(const char *path, const char *mode) {
  FILE *file = fopen(path, mode);
  if (!file) {
    fprintf(stderr, "grbl_driver: cannot write %s: %s\n", path, strerror(errno));
    exit(2);
  }
  setvbuf(file, NULL, _IOFBF, 1 << 20);
  return file;
}

int main(int argc, char **argv) {
  double cpu_ms = 0.0, latency_ms = 0.0, limit_s = 86400.0;
  line_options = (struct host_options){115200.0, 127, 0.0};
  const char *program = NULL;
  for (int k = 1; k < argc; k++) {
    const char *arg = argv[k];
    if (arg[0] != '-' || arg[1] == 0) {
      if (program) usage("one program only");
      program = arg;
      continue;
    }
    if (arg[2] != 0 || k + 1 >= argc) usage("options are -X VALUE");
    const char *value = argv[++k];
    switch (arg[1]) {
    case 's': host_add_line(value, 0, true); break;
    case 'b': line_options.baud = number(value, "-b"); break;
    case 'w': line_options.window = (int)number(value, "-w"); break;
    case 'c': cpu_ms = number(value, "-c"); break;
    case 'l': latency_ms = number(value, "-l"); break;
    case 'r': host_log_replies(open_log(value, "w")); break;
    case 'k': block_log = open_log(value, "wb"); break;
    case 't': trace_log = open_log(value, "wb"); break;
    case 'm': limit_s = number(value, "-m"); break;
    default: usage("unknown option");
    }
  }
  if (!program) usage("no program");
  program_name = program;
  FILE *input = strcmp(program, "-") ? fopen(program, "r") : stdin;
  if (!input) {
    fprintf(stderr, "grbl_driver: cannot read %s: %s\n", program, strerror(errno));
    return 2;
  }
  char *raw = NULL;
  size_t room = 0;
  int source = 0;
  while (getline(&raw, &room, input) >= 0) host_add_line(raw, ++source, false);
  free(raw);
  if (input != stdin) fclose(input);

  line_options.latency_s = latency_ms / 1000.0;
  host_setup(&line_options);
  cpu_ticks_per_block = (uint64_t)(cpu_ms * (CLOCK_HZ / 1000));
  limit_ticks = (uint64_t)(limit_s * CLOCK_HZ);
  board_power_up();
  grbl_main(); /* never returns: the report ends the process */
  return 3;
}
