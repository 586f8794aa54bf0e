// Planted: the experiment wing includes the live wing above it.
#include "app/live/watch.h"
