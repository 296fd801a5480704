#include "api2_plugin.hpp"
