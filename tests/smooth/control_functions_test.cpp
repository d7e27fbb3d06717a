#include "surfgrid/smooth/control_functions.h"
#include <catch2/catch.hpp>
