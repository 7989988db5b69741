// Every op family of the engine, for code that uses many of them.
#pragma once
#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "framework/ops/dropout.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/matmul.h"
#include "framework/ops/sparse.h"
#include "framework/core/rng.h"
