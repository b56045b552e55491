/* mb_rng.c -- SplitMix64 counter stream of the irregular sea (see mb_rng.h; sea_state.uniform_stream). */
#include "mb_rng.h"

uint64_t mb_rng_bits(uint64_t seed, uint64_t i)
{
    uint64_t z = seed + i * UINT64_C(0x9E3779B97F4A7C15); /* unsigned arithmetic wraps modulo 2^64 */
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

double mb_rng_uniform(uint64_t seed, uint64_t i)
{
    return (double)(mb_rng_bits(seed, i) >> 11) * 0x1.0p-53; /* top 53 bits, exact in a double */
}

void mb_rng_stream(uint64_t seed, uint64_t first, size_t count, double *out)
{
    for (size_t k = 0; k < count; k++)
        out[k] = mb_rng_uniform(seed, first + (uint64_t)k);
}
