/* mb_rng.h -- the portable generator of the irregular sea (mirror of moored_body/sea_state.py).
 *
 * SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) used as a counter-based stream: draw i = 1, 2, ... of
 * seed s is
 *     z = s + i * 0x9E3779B97F4A7C15            (mod 2^64)
 *     z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9  (mod 2^64)
 *     z = (z ^ (z >> 27)) * 0x94D049BB133111EB  (mod 2^64)
 *     x = z ^ (z >> 31)
 * and its double is (x >> 11) * 2^-53 in [0, 1) (the top 53 bits). WaveField.components draws the n
 * frequency jitters first (draws 1..n), then the n phases (draws n+1..2n); a short-crested sea's direction d
 * (0-based) takes draws 2 n d + 1 .. 2 n (d + 1) in the same order (mb_sim.c components). The version is recorded in the
 * simulator state (Python Simulator.get_state, mb_sim_state_save); any change of the stream changes it.
 */
#ifndef MB_RNG_H
#define MB_RNG_H

#include <stddef.h>
#include <stdint.h>

#define MB_WAVE_GENERATOR "splitmix64 v1"
#define MB_WAVE_GENERATOR_VERSION 1
#define MB_SEED_MAX INT64_MAX

/* the 64-bit output of draw i (1-based) of seed s */
uint64_t mb_rng_bits(uint64_t seed, uint64_t i);
/* its double in [0, 1) */
double mb_rng_uniform(uint64_t seed, uint64_t i);
/* draws first .. first + count - 1 into out */
void mb_rng_stream(uint64_t seed, uint64_t first, size_t count, double *out);

#endif
