#pragma once
#include <hairmesh/common.hpp>
