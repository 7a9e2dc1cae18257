// SPDX-License-Identifier: Apache-2.0
// The C++ API of libhairmesh in one include.
#pragma once

#include <hairmesh/common.hpp>
#include <hairmesh/geometry.hpp>
#include <hairmesh/io.hpp>
#include <hairmesh/mesh.hpp>
#include <hairmesh/modeling.hpp>
#include <hairmesh/plugins.hpp>
#include <hairmesh/scalp.hpp>
#include <hairmesh/select.hpp>
#include <hairmesh/sim.hpp>
#include <hairmesh/render.hpp>
#include <hairmesh/solve.hpp>
#include <hairmesh/strands.hpp>
#include <hairmesh/style.hpp>
#include <hairmesh/subdiv.hpp>
#include <hairmesh/threads.hpp>
#include <hairmesh/topology.hpp>
#include <hairmesh/volume.hpp>
#include <hairmesh/version.h>
