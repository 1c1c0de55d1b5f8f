"""Compiled kernels of the wave synthesis: FFT bin sums and the wave-integral table lookup.

Both do, element by element and in the same order, the float64 arithmetic of the numpy
expressions they replace (``np.bincount`` sums, bilinear interpolation), compiled without
fastmath, so their results are those bits (tests/test_waves.py, tests/test_heavepitch.py); they
exist because numpy's passes over large complex arrays (one ``bincount`` per series and part,
fancy indexing of a 2001 x 101 x 6 complex table) cost more than the FFT of a chunk of seas.
"""

from __future__ import annotations

from numba import njit

_JIT = dict(cache=True, nogil=True)


@njit(**_JIT)
def bin_spectrum(cell, values, n_bins, scale, dc_scale, spec):
    """One-sided FFT spectrum of summed components.

    ``spec[l, j, b] = scale * sum_r values[r, j]`` over the components r with
    ``cell[r] = l * n_bins + b``, summed in the order of r; the DC bin (b = 0) is
    ``dc_scale`` times the real part of its sum. ``spec`` complex[n_lead, n_extra, >= n_bins] must
    be zero on entry (bins from n_bins on stay zero).
    """
    n_lead, n_extra = spec.shape[0], spec.shape[1]
    for r in range(cell.shape[0]):
        lead = cell[r] // n_bins
        b = cell[r] - lead * n_bins
        for j in range(n_extra):
            spec[lead, j, b] += values[r, j]
    for lead in range(n_lead):
        for j in range(n_extra):
            spec[lead, j, 0] = spec[lead, j, 0].real * dc_scale
            for b in range(1, n_bins):
                s = spec[lead, j, b]
                spec[lead, j, b] = complex(s.real * scale, s.imag * scale)


@njit(**_JIT)
def bilinear_complex(table, x, y, x_first, x_step, y_step, out):
    """Bilinear interpolation of ``table[i, j, :]`` (complex) at ``u = (x - x_first) / x_step``,
    ``v = |y| / y_step`` (node units, clipped to the table), into ``out[n, :]``."""
    u_max = table.shape[0] - 1.000001
    v_max = table.shape[1] - 1.000001
    for r in range(x.shape[0]):
        u = min(max((x[r] - x_first) / x_step, 0.0), u_max)
        v = min(max(abs(y[r]) / y_step, 0.0), v_max)
        i = int(u)
        j = int(v)
        fu = u - i
        fv = v - j
        gu = 1.0 - fu
        gv = 1.0 - fv
        for m in range(table.shape[2]):
            a = table[i, j, m]
            b = table[i, j + 1, m]
            c = table[i + 1, j, m]
            d = table[i + 1, j + 1, m]
            out[r, m] = complex((a.real * gv + b.real * fv) * gu + (c.real * gv + d.real * fv) * fu,
                                (a.imag * gv + b.imag * fv) * gu + (c.imag * gv + d.imag * fv) * fu)
