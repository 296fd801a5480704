#include "future_api_plugin.hpp"
