// allowed: its own and its dependency's headers
#include "high/inner.hpp"
#include "low/inner.hpp"
#include <hairmesh/low.hpp>
