#pragma once
#include <hairmesh/low.hpp>
