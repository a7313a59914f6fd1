/* host.c - the computer that streams a program to Grbl, and the serial line between them.

   What a streamer sends of a line is what Grbl's own stream.py sends: the line without its
   whitespace and its (...) comments, in upper case, and a '\n'; a line with nothing left
   is not sent (stream.py would send the bare '\n', which Grbl answers with ok).  The settings
   go first, and the program starts once Grbl has answered all of them.

   The protocol (options.window):
     - character counting (stream.py; window 127 = RX_BUFFER_SIZE - 1): a line goes out as
       soon as the bytes sent and not yet answered, with it, fit the window (a line longer
       than the window goes out alone);
     - send and wait (window 0): the next line goes out when the last one is answered.
   Each direction of the line carries one byte every 10 / baud seconds (8N1).  A reply
   ("ok", "error:N") reaches the host when its last byte has crossed, and the host acts on it
   options.latency_s later.

   Part of subtraj's Grbl test driver (GPL-3.0-or-later, as it builds with Grbl). */
#include <stdlib.h>
#include <string.h>

#include "driver.h"

struct line {
  char *text; /* what is sent, '\n' included */
  int length;
  int source; /* line number in the program (settings: 0) */
  bool setting;
};

static struct line *lines;
static int line_count, line_capacity, setting_count;
static uint64_t byte_ticks, latency_ticks;
static int window;

static bool ready, started;
static uint64_t start_tick, last_reply_tick;
static int next_send;   /* the next line to go out */
static int next_answer; /* the oldest line not answered */
static int lines_read;  /* line ends Grbl's main loop has read */
static long in_flight;  /* bytes sent and not answered */

/* host -> Grbl: the bytes of lines wire_line .. next_send - 1, from wire_offset on */
static int wire_line, wire_offset;
static uint64_t wire_due = NEVER;

/* Grbl -> host: replies on their way, each due when its last byte arrives */
#define REPLY_TEXT 96
#define REPLY_QUEUE 4096
struct reply {
  uint64_t due;
  char text[REPLY_TEXT];
};
static struct reply replies[REPLY_QUEUE];
static int reply_head, reply_tail;
static uint64_t tx_free; /* when Grbl's UART has sent every byte written so far */
static char partial[REPLY_TEXT];
static int partial_length;

static FILE *reply_log;
static struct host_counts counts;

void host_setup(const struct host_options *options) {
  byte_ticks = options->baud > 0 ? (uint64_t)(10.0 * CLOCK_HZ / options->baud + 0.5) : 0;
  latency_ticks = (uint64_t)(options->latency_s * CLOCK_HZ + 0.5);
  window = options->window;
}

void host_log_replies(FILE *log) { reply_log = log; }
const struct host_counts *host_counts(void) { return &counts; }
void host_count_overflow(void) { counts.rx_overflows++; }

/* stream.py's cleaning: no whitespace, no (...) comments, upper case. */
static int clean(const char *raw, char *out, int room) {
  int n = 0;
  bool comment = false;
  for (const char *c = raw; *c && *c != '\n' && *c != '\r'; c++) {
    if (comment) {
      comment = *c != ')';
    } else if (*c == '(') {
      comment = true;
    } else if ((unsigned char)*c > ' ' && n < room - 1) {
      out[n++] = (*c >= 'a' && *c <= 'z') ? (char)(*c - 'a' + 'A') : *c;
    }
  }
  out[n] = 0;
  return n;
}

void host_add_line(const char *raw, int source_line, bool setting) {
  size_t room = strlen(raw) + 2;
  char *text = malloc(room);
  int n = text ? clean(raw, text, (int)room - 1) : 0;
  if (!text || n == 0) {
    free(text);
    return;
  }
  if (line_count == line_capacity) {
    line_capacity = line_capacity ? 2 * line_capacity : 1024;
    lines = realloc(lines, (size_t)line_capacity * sizeof *lines);
    if (!lines) {
      fprintf(stderr, "grbl_driver: out of memory\n");
      exit(3);
    }
  }
  text[n] = '\n';
  text[n + 1] = 0;
  lines[line_count] = (struct line){text, n + 1, source_line, setting};
  line_count++;
  if (setting) setting_count = line_count;
}

int host_program_lines(void) { return line_count - setting_count; }
bool host_done(void) { return ready && next_answer == line_count; }
bool host_started(void) { return started; }
uint64_t host_start_tick(void) { return start_tick; }
uint64_t host_last_reply_tick(void) { return last_reply_tick; }

int host_executing_line(void) {
  if (lines_read == 0 || lines_read > line_count) return 0;
  return lines[lines_read - 1].source;
}

void host_line_read(void) { lines_read++; }

/* Send what the protocol allows now. */
static void host_send(void) {
  if (!ready) return;
  for (;;) {
    if (!started && next_send == setting_count) {
      if (next_answer < setting_count) return; /* the settings are answered first */
      started = true;
      start_tick = clock_now;
    }
    if (next_send >= line_count) return;
    int length = lines[next_send].length;
    if (window > 0 ? (in_flight > 0 && in_flight + length > window) : in_flight > 0) return;
    if (wire_line == next_send) wire_due = clock_now + byte_ticks; /* the line was idle */
    in_flight += length;
    if (!lines[next_send].setting) {
      counts.lines++;
      counts.bytes += length;
    }
    next_send++;
  }
}

void host_grbl_ready(void) {
  ready = true;
  host_send();
}

uint64_t host_rx_due(void) { return wire_due; }

void host_rx_fire(void) {
  uint8_t byte = (uint8_t)lines[wire_line].text[wire_offset++];
  if (wire_offset == lines[wire_line].length) {
    wire_line++;
    wire_offset = 0;
  }
  wire_due = wire_line < next_send ? clock_now + byte_ticks : NEVER;
  board_receive_byte(byte);
}

uint64_t host_reply_due(void) { return reply_tail == reply_head ? NEVER : replies[reply_tail].due; }

void host_grbl_wrote(uint8_t byte) {
  uint64_t begin = tx_free > clock_now ? tx_free : clock_now;
  tx_free = begin + byte_ticks;
  if (byte == '\r') return;
  if (byte != '\n') {
    if (partial_length < REPLY_TEXT - 1) partial[partial_length++] = (char)byte;
    return;
  }
  partial[partial_length] = 0;
  partial_length = 0;
  if (partial[0] == 0) return;
  int next = (reply_head + 1) % REPLY_QUEUE;
  if (next == reply_tail) {
    fprintf(stderr, "grbl_driver: more than %d replies on the line\n", REPLY_QUEUE);
    exit(3);
  }
  replies[reply_head].due = tx_free + latency_ticks;
  memcpy(replies[reply_head].text, partial, REPLY_TEXT);
  reply_head = next;
}

static void note_error(const struct line *line, const char *text) {
  size_t used = strlen(counts.first_errors);
  if (counts.errors > 8 || used + 120 > sizeof counts.first_errors) return;
  snprintf(counts.first_errors + used, sizeof counts.first_errors - used,
           "%sline %d '%.*s' -> %s", used ? "; " : "", line->source,
           line->length - 1 > 60 ? 60 : line->length - 1, line->text, text);
}

void host_reply_fire(void) {
  const char *text = replies[reply_tail].text;
  reply_tail = (reply_tail + 1) % REPLY_QUEUE;
  if (!ready) { /* what Grbl prints while it boots (a blank EEPROM: error:7) is no answer */
    if (strncmp(text, "Grbl ", 5) == 0) host_grbl_ready();
    return;
  }
  bool answer = strcmp(text, "ok") == 0 || strncmp(text, "error:", 6) == 0;
  if (!answer || next_answer >= line_count) {
    if (strncmp(text, "ALARM:", 6) == 0) counts.alarms++;
    if (reply_log) fprintf(reply_log, "-\t%s\n", text);
    return;
  }
  struct line *line = &lines[next_answer];
  if (text[0] == 'e') {
    if (line->setting) {
      counts.setting_errors++;
    } else {
      counts.errors++;
      note_error(line, text);
    }
  }
  if (reply_log && line->setting) {
    fprintf(reply_log, "$\t%.*s\t%s\n", line->length - 1, line->text, text);
  } else if (reply_log) {
    fprintf(reply_log, "%d\t%s\n", line->source, text);
  }
  in_flight -= line->length;
  next_answer++;
  last_reply_tick = clock_now;
  host_send();
}
