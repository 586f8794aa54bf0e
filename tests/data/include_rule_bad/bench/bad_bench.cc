// Planted: a benchmark includes the command line's header.
#include "app/commands.h"
