/*
 * serve_config.h - the settings of `colimpact serve`: one table of every
 * option (its flag, its environment variable, its range, its default and
 * what it means), read from the environment (COLIMPACT_PORT, ...) and then
 * from the flags, which win.  The same table writes `colimpact serve
 * --help`, so the help, the parser and the environment cannot drift apart;
 * man/colimpact.1 lists the same options (a test holds them together).
 */
#ifndef COLIMPACT_SERVE_CONFIG_H
#define COLIMPACT_SERVE_CONFIG_H

#include "http.h"

#include <stdio.h>

/* Fill cfg from the defaults (http_config_default), then the environment
   (getenv of each option's variable), then args[0..n) (the flags after
   `serve`).  Returns 0 to serve; 1 when --help was asked (the help is
   written to out, nothing to serve); 2 on a bad flag, value or variable
   (the reason, naming it, written to err).  The strings of cfg point into
   args or the environment: keep them alive while cfg is used. */
int sc_parse(http_config *cfg, int n, char **args, FILE *out, FILE *err);

/* The help of `colimpact serve`: every option with its meaning, range,
   variable and default (the defaults of this machine: threads = cores). */
void sc_help(FILE *out);

/* The number of options and the flag and variable of option i (tests,
   the man page check). */
int sc_count(void);
const char *sc_flag(int i);
const char *sc_env(int i);

#endif
