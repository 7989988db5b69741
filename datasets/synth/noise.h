// Deterministic procedural noise for the synthetic scan generator (issue 5, design.md §6): hashed lattice value
// noise (Perlin 1985's value-noise variant) and its fractal sum, evaluated on 3D surface points so that the fields
// have no seams across UV charts. Pure functions of (point, seed): no state, the same on every thread.
#pragma once
#include <cstdint>

namespace hf::data::noise {

// A 64-bit mix of integers (SplitMix64's finaliser, Steele et al. 2014): well spread, cheap.
uint64_t hash64(uint64_t x);
uint64_t hash_cell(int64_t ix, int64_t iy, int64_t iz, uint64_t seed);

// Uniform [0, 1) value of a lattice cell.
double cell_uniform(int64_t ix, int64_t iy, int64_t iz, uint64_t seed);

// Value noise in [0, 1] at point p (in cells: p / feature size), trilinear with a smoothstep fade.
double value3(double x, double y, double z, uint64_t seed);

// Fractal sum of `octaves` value-noise layers (each twice the frequency, `gain` the amplitude), centred: roughly in
// [-0.5, 0.5] with zero mean. `scale` is the feature size of the first octave in the units of (x, y, z).
double fbm3(double x, double y, double z, double scale, int octaves, uint64_t seed, double gain = 0.5);

// Sparse dots: for each lattice cell of size `cell`, a dot at a random point inside it with probability `density`,
// of radius `radius` (same units) and a smooth profile; returns the strongest dot's value in [0, 1] at p (the 27
// neighbouring cells are searched, so radius <= cell).
double dots3(double x, double y, double z, double cell, double density, double radius, uint64_t seed);

}  // namespace hf::data::noise
