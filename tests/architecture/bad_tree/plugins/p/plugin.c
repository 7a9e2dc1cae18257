#include <hairmesh/high.hpp>
#include "low/inner.hpp"
