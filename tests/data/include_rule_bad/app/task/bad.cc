// Planted: the task wing includes the experiment wing above it.
#include "app/experiment/training.h"
