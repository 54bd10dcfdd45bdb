#pragma once
// Small scenes built in code for integrator tests with analytic answers.

#include "viscache/scene/scene.h"

namespace viscache::test {

/// A closed cube [-1,1]^3 whose inside walls are all Lambertian with `albedo` and emit `Le`
/// (two-sided), with a camera at the centre. Every ray sees radiance
/// Le * sum_{k=0}^{D} albedo^k for max depth D (Le / (1 - albedo) without a limit).
Scene makeFurnaceBox(float albedo, float Le);

}  // namespace viscache::test
