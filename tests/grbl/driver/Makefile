# Builds grbl_driver: Grbl 1.1h's own sources (../vendor/grbl-1.1h/grbl, unmodified) with
# this folder's driver.  `make BUILD=DIR` puts everything in DIR (the tests use a cache).
# Grbl's serial.c and eeprom.c are hardware drivers and are not built: board.c stands in.
GRBL   ?= ../vendor/grbl-1.1h/grbl
BUILD  ?= build
CC     ?= cc
OPT    ?= -O2
HERE   := $(dir $(abspath $(lastword $(MAKEFILE_LIST))))
FLAGS   = $(OPT) -std=gnu99 -DF_CPU=16000000UL -I$(HERE) -I$(GRBL)
UNITS   = coolant_control gcode jog limits motion_control nuts_bolts planner print probe \
          protocol report settings spindle_control stepper system
DRIVER  = board clock host grbl_driver
WRAPS   = protocol_buffer_synchronize protocol_execute_realtime plan_buffer_line
OBJECTS = $(UNITS:%=$(BUILD)/grbl/%.o) $(BUILD)/grbl/main.o $(DRIVER:%=$(BUILD)/%.o)

$(BUILD)/grbl_driver: $(OBJECTS)
	$(CC) -o $@ $(OBJECTS) $(WRAPS:%=-Wl,--wrap=%) -lm

# Grbl's code as it is (its warnings are Grbl's, not ours)
$(BUILD)/grbl/%.o: $(GRBL)/%.c $(wildcard $(GRBL)/*.h) $(HERE)avr/*.h | $(BUILD)/grbl
	$(CC) $(FLAGS) -w -c $< -o $@
$(BUILD)/grbl/main.o: $(GRBL)/main.c $(wildcard $(GRBL)/*.h) | $(BUILD)/grbl
	$(CC) $(FLAGS) -w -Dmain=grbl_main -c $< -o $@
$(BUILD)/%.o: $(HERE)%.c $(HERE)driver.h $(wildcard $(GRBL)/*.h) | $(BUILD)
	$(CC) $(FLAGS) -Wall -Wextra -c $< -o $@

$(BUILD) $(BUILD)/grbl:
	mkdir -p $@

clean:
	rm -rf $(BUILD)
.PHONY: clean
