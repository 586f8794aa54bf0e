// Planted: a test of the task wing includes the command line's header.
#include "app/cli_main.h"
