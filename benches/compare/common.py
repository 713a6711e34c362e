"""Shared timing helper of the comparison scripts."""

import statistics
import timeit


def median_time(fn, repeat=15):
    """Median over `repeat` timings of batches lasting about 0.1 s (criterion reports a
    central estimate too, so ratios compare like with like)."""
    number = 1
    while timeit.timeit(fn, number=number) < 0.1:
        number *= 2
    return statistics.median(timeit.repeat(fn, number=number, repeat=repeat)) / number
