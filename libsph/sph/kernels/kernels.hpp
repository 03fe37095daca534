#pragma once
// The kernels module in one include: shapes, evaluation, runtime type and dispatch.
#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/kernels/kernel_eval.hpp"
#include "sph/kernels/kernel_shapes.hpp"
#include "sph/kernels/kernel_type.hpp"
