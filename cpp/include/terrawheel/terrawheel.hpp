// SPDX-License-Identifier: MIT
#pragma once
/// \file terrawheel.hpp
/// All of terrawheel: the Muro (1993) driven rigid wheel on soft ground, and the Wong-Reece (1967) wheel beside it.

#include "terrawheel/bekker.hpp"
#include "terrawheel/errors.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/kinematics.hpp"
#include "terrawheel/laws.hpp"
#include "terrawheel/options.hpp"
#include "terrawheel/parameters.hpp"
#include "terrawheel/presets.hpp"
#include "terrawheel/quadrature.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/solver.hpp"
#include "terrawheel/stress.hpp"
#include "terrawheel/sweep.hpp"
#include "terrawheel/tabulated_wheel.hpp"
#include "terrawheel/units.hpp"
#include "terrawheel/version.hpp"
#include "terrawheel/wheel_slip.hpp"
#include "terrawheel/wong_reece.hpp"
