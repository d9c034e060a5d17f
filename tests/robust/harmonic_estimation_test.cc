#include "design/robust/harmonic_estimation.h"

#include <gtest/gtest.h>
