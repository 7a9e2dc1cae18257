// an upward private include, an upward public one through the umbrella, a heavy one
#include "high/inner.hpp"
#include <hairmesh/all.hpp>
#include <openvdb/openvdb.h>
