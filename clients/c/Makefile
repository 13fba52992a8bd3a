# The example reader: make -C clients/c  (the header needs nothing but POSIX and GCC/Clang builtins)
CC ?= gcc
CFLAGS ?= -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror
LDLIBS ?= -lrt

whitecap_shm_example: example.c whitecap_shm.h
	$(CC) $(CFLAGS) -o $@ example.c $(LDLIBS)

.PHONY: clean
clean:
	rm -f whitecap_shm_example
