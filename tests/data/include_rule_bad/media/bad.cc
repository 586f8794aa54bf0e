#include "sim/internal/detail.h"  // another module's internals
