#pragma once
#include <hairmesh/low.hpp>
#include <hairmesh/high.hpp>
