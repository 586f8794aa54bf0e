#include "learn/env.h"  // sim must not include learn
